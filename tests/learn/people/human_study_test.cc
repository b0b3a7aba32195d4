// learn/people/human_study: the study design (pages, counterbalancing, answer checks). The pages
// themselves are tested in Chromium by tests/web/web_test.py.
#include "learn/people/human_study.h"

#include <sqlite3.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "core/error.h"
#include "learn/people/label_db.h"
#include "tests/learn/people/people_test_util.h"
#include "tests/test_util.h"

using namespace stylecost;
namespace fs = std::filesystem;
using nlohmann::json;

TEST_CASE("study plans: every page once, shuffled, positions counterbalanced") {
  const StudyDesign d = test::Design();
  // Study 1: participant n sees task (n - 1) mod 2; one page per style and instance, with the
  // learned costs and SSD.
  std::map<std::pair<std::string, int>, int> position;  // (cost, position) -> count
  std::set<std::string> orders;
  for (int n = 1; n <= 12; ++n) {
    const json plan = StudyPlan(d, 1, n);
    CHECK(plan == StudyPlan(d, 1, n));  // deterministic
    REQUIRE(plan.size() == 3 * 2);
    std::set<std::string> pages;
    for (const auto& p : plan) {
      CHECK(p["task"] == d.tasks[(n - 1) % 2]);
      CHECK(p["kind"] == "study1");
      pages.insert(p["style"].get<std::string>() + "/" + p["instance"].get<std::string>());
      REQUIRE(p["motions"].size() == 3);
      std::set<std::string> costs;
      for (size_t k = 0; k < 3; ++k) {
        const json& m = p["motions"][k];
        costs.insert(m["cost"]);
        if (m["cost"] != "ssd") CHECK(m["style"] == p["style"]);
        ++position[{m["cost"], static_cast<int>(k)}];
      }
      CHECK(costs == std::set<std::string>{"featurized", "neural", "ssd"});
    }
    CHECK(pages.size() == plan.size());
    std::string o;
    for (const auto& p : plan)
      o += p["style"].get<std::string>() + p["instance"].get<std::string>();
    orders.insert(o);
  }
  CHECK(orders.size() > 3);  // page orders differ between participants
  for (const std::string c : {"featurized", "neural", "ssd"})
    for (int k = 0; k < 3; ++k) CHECK(position[{c, k}] == 12 * 6 / 3);
  // Study 2: every instance x learned cost, each with every style's motion plus SSD.
  const json plan2 = StudyPlan(d, 2, 1);
  REQUIRE(plan2.size() == 2 * 2 * 2);
  for (const auto& p : plan2) {
    REQUIRE(p["motions"].size() == 4);
    for (const auto& m : p["motions"]) CHECK((m["cost"] == "ssd" || m["cost"] == p["set_cost"]));
  }
  // What the browser sees does not say which cost made which motion.
  const json pub = PublicPage(d, plan2[0]);
  CHECK(pub.dump().find("featurized") == std::string::npos);
  CHECK(pub.dump().find("neural") == std::string::npos);
  CHECK(pub["videos"].size() == 4);
  for (const auto& v : pub["videos"]) {
    CHECK(v.get<std::string>().rfind("stimuli/", 0) == 0);
    CHECK(d.videos.count(d.Resolve(v)) == 1);
  }
  CHECK(d.Resolve("stimuli/0000000000000000.mp4") == "");
  CHECK(d.Resolve("videos/carry/i1/ssd.mp4") == "");  // real names are not served
}

TEST_CASE("study design: an unfinished run or one without videos is refused with what to do") {
  const fs::path dir = test::TempDir("stylecost_study_design");
  CHECK_THROWS_WITH(LoadStudyDesign((dir / "none").string()),
                    Catch::Contains("not a stylecost run directory (no manifest.json)"));
  test::WriteText(dir, "manifest.json", R"({"status": "running", "config": {}})");
  CHECK_THROWS_WITH(LoadStudyDesign(dir.string()),
                    Catch::Contains("status: the run is 'running', expected complete"));
  test::WriteText(dir, "manifest.json",
                  R"({"status": "complete", "config": {"name": "x", "seed": 1,
                      "styles": [{"name": "sad"}], "costs": ["featurized", "ssd"]}})");
  test::WriteText(dir, "metrics.json",
                  R"({"motions": [{"task": "carry", "instance": "i", "style": null,
                      "cost": "ssd", "video": ""}]})");
  CHECK_THROWS_WITH(LoadStudyDesign(dir.string()),
                    Catch::Contains("has no video: the study shows videos; run the experiment "
                                    "again with --video study"));
}

TEST_CASE("study answers: malformed answers are refused with the field that is wrong") {
  const StudyDesign d = test::Design();
  const json p1 = StudyPlan(d, 1, 1)[0];
  json good = {{"free", {"a", "b", ""}},
               {"ratings",
                {{{"happy", 1}, {"sad", 7}, {"hesitant", 4}},
                 {{"happy", 2}, {"sad", 2}, {"hesitant", 2}},
                 {{"happy", 3}, {"sad", 3}, {"hesitant", 3}}}},
               {"choice", 2}};
  CHECK(CheckPageAnswer(d, p1, good) == "");
  json bad = good;
  bad["ratings"][1]["sad"] = 8;
  CHECK(CheckPageAnswer(d, p1, bad) == "answer.ratings[1].sad: expected an integer 1..7");
  bad = good;
  bad["choice"] = 3;
  CHECK(CheckPageAnswer(d, p1, bad) == "answer.choice: expected a motion index 0..2");
  // Integers beyond int that would wrap to a valid value (2^32 + 2 -> 2, 2^32 + 4 -> 4).
  bad = good;
  bad["choice"] = 4294967298LL;
  CHECK(CheckPageAnswer(d, p1, bad) == "answer.choice: expected a motion index 0..2");
  bad = good;
  bad["ratings"][0]["happy"] = 4294967300LL;
  CHECK(CheckPageAnswer(d, p1, bad) == "answer.ratings[0].happy: expected an integer 1..7");
  bad = good;
  bad["free"] = {"x"};
  CHECK(CheckPageAnswer(d, p1, bad) == "answer.free: expected 3 texts");
  bad = good;
  bad["extra"] = 1;
  CHECK(CheckPageAnswer(d, p1, bad).find("answer.extra: unknown field") == 0);
  bad = good;
  bad["ratings"][0].erase("hesitant");
  CHECK(CheckPageAnswer(d, p1, bad).find("answer.ratings[0]") == 0);
  const json p2 = StudyPlan(d, 2, 1)[0];
  json r = {
      {"ranks", {{"happy", {0, 1, 2, 3}}, {"sad", {3, 2, 1, 0}}, {"hesitant", {1, 0, 3, 2}}}}};
  CHECK(CheckPageAnswer(d, p2, r) == "");
  r["ranks"]["sad"] = {0, 0, 1, 2};
  CHECK(CheckPageAnswer(d, p2, r) == "answer.ranks.sad: expected each motion index 0..3 once");
  CHECK(CheckPageAnswer(d, p2, json::array()) == "answer: expected a JSON object");
}
