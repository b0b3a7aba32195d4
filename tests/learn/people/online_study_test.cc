// learn/people/online_study.h and study_api.h: platform ids (one attempt per id, resume), the
// comprehension check, catch trials and repeats in the plan, forced viewing, the code issued only
// with the last committed answer, screen-out and the exclusion rule at export; the database's
// migration from schema 1.
#include "learn/people/online_study.h"

#include <sqlite3.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "learn/people/study_api.h"
#include "tests/learn/people/people_test_util.h"
#include "tests/test_util.h"

using namespace stylecost;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

OnlineStudyConfig Prolific() {
  OnlineStudyConfig c;
  c.platform = "prolific";
  c.completion_code = "C0MPL3TE";
  c.screenout_code = "SCR33N";
  c.comprehension = {{"What do you judge?", {"The robot's colour", "How the motion looks"}, 1}};
  c.catch_trials = {CatchTrial{"identical", "", "ssd", 2},
                    CatchTrial{"instructed", "happy", "neural", 2}};
  c.repeats = 1;
  REQUIRE(ApplyPlatformPreset(&c, false).empty());
  return c;
}

json Viewing(const json& page) {
  return {{"plays", std::vector<int>(page["videos"].size(), 1)}, {"replays", 0}, {"ms", 4000}};
}

// A valid answer to the public page; pass_check false answers a catch page wrongly.
json AnswerFor(const StudyDesign& d, const json& page, bool pass_check = true) {
  const std::string kind = page["kind"];
  const size_t n = page["videos"].size();
  if (kind == "catch_identical") return {{"same", pass_check}};
  if (kind == "catch_instructed") {
    const std::string q = page["question"];
    const int robot = q[q.find("Robot ") + 6] - '1';
    return {{"choice", pass_check ? robot : 1 - robot}};
  }
  if (kind == "study1") {
    json r = json::array(), f = json::array();
    for (size_t i = 0; i < n; ++i) {
      json x;
      for (const auto& s : d.styles) x[s] = 4;
      r.push_back(x);
      f.push_back("fine");
    }
    return {{"free", f}, {"ratings", r}, {"choice", 0}};
  }
  json ranks;
  for (const auto& s : d.styles) {
    json o = json::array();
    for (size_t i = 0; i < n; ++i) o.push_back(i);
    ranks[s] = o;
  }
  return {{"ranks", ranks}};
}

ApiReply Submit(StudyApi& api, const StudyDesign& d, const json& state, bool pass = true) {
  return api.Answer({{"participant", state["participant"]},
                     {"page", state["page_index"]},
                     {"answer", AnswerFor(d, state["page"], pass)},
                     {"viewing", Viewing(state["page"])}});
}

}  // namespace

TEST_CASE("online study: platform presets fill the ids and exit URLs and refuse what is missing") {
  OnlineStudyConfig c;
  c.platform = "prolific";
  CHECK_THAT(ApplyPlatformPreset(&c, false), Catch::StartsWith("completion_code:"));
  c.completion_code = "ABC";
  CHECK(ApplyPlatformPreset(&c, false).empty());
  CHECK(c.id_params == std::vector<std::string>{"PROLIFIC_PID", "STUDY_ID", "SESSION_ID"});
  CHECK(c.require_id);
  CHECK(ExitUrl(c.completion_url, c.completion_code, {}) ==
        "https://app.prolific.com/submissions/complete?cc=ABC");
  OnlineStudyConfig m;
  m.platform = "mturk";
  CHECK(ApplyPlatformPreset(&m, false).empty());
  CHECK(ExitUrl(m.completion_url, "x y",
                {{"turkSubmitTo", "https://workersandbox.mturk.com"}, {"assignmentId", "A&1"}}) ==
        "https://workersandbox.mturk.com/mturk/externalSubmit?assignmentId=A%261&code=x%20y");
  OnlineStudyConfig bad;
  bad.completion_url = "https://x.org/done?who={workerId}";
  CHECK_THAT(ApplyPlatformPreset(&bad, false), Catch::StartsWith("completion_url: {workerId}"));
  OnlineStudyConfig same = c;
  same.screenout_code = same.completion_code;
  CHECK_THAT(ApplyPlatformPreset(&same, true), Catch::StartsWith("screenout_code:"));
  const StudyDesign d = test::Design();
  OnlineStudyConfig t;
  t.catch_trials = {CatchTrial{"identical", "angry", "neural", 2}};
  CHECK_THAT(CheckCatchTrials(t, d.styles, d.learned_costs),
             Catch::StartsWith("catch_trials[0].style: 'angry'"));
  t.catch_trials = {CatchTrial{"identical", "", "gp", 2}};
  CHECK_THAT(CheckCatchTrials(t, d.styles, d.learned_costs),
             Catch::StartsWith("catch_trials[0].cost: 'gp'"));
}

TEST_CASE("online study: catch trials and repeats join every plan at spread positions") {
  const StudyDesign d = test::Design();
  const OnlineStudyConfig c = Prolific();
  for (int number = 1; number <= 6; ++number) {
    const json base = StudyPlan(d, 1, number);
    const json plan = AddCheckPages(d, c, 1, number, base);
    REQUIRE(plan.size() == base.size() + 3);
    CHECK(plan[0]["kind"] == "study1");  // never a check first
    int catches = 0;
    for (size_t k = 0; k < plan.size(); ++k) {
      const std::string kind = plan[k]["kind"];
      if (kind == "catch_identical") {
        CHECK(plan[k]["motions"][0] == plan[k]["motions"][1]);
        CHECK(plan[k]["motions"][0]["cost"] == "ssd");
        ++catches;
      } else if (kind == "catch_instructed") {
        CHECK(plan[k]["choose"] == 1);  // "choose Robot 2", whichever clip is there
        CHECK((plan[k]["motions"][0]["cost"] == "neural") !=
              (plan[k]["motions"][1]["cost"] == "neural"));
        ++catches;
      }
    }
    CHECK(catches == 2);
    // The repeat: the first page's motions again, last, in another placement.
    const json& r = plan.back();
    REQUIRE(r.contains("repeat_of"));
    const json& first = plan[r["repeat_of"].get<int>()];
    CHECK(first["instance"] == r["instance"]);
    CHECK(first["motions"] != r["motions"]);
    CHECK(first["motions"].size() == r["motions"].size());
    CHECK(plan == AddCheckPages(d, c, 1, number, base));  // deterministic
  }
  // Study 2 gets the catch trials, not the repeats.
  CHECK(AddCheckPages(d, c, 2, 1, StudyPlan(d, 2, 1)).size() == StudyPlan(d, 2, 1).size() + 2);
}

TEST_CASE("online study: one attempt per platform id and the code only with the last answer") {
  const fs::path dir = test::TempDir("stylecost_online_api");
  LabelDb db((dir / "people.sqlite").string());
  StudyDesign d = test::Design();
  d.run_dir = dir.string();
  StudyApi api(d, Prolific(), &db);
  const json entry = {{"PROLIFIC_PID", "5f00aa"}, {"STUDY_ID", "s1"}, {"SESSION_ID", "x1"}};
  // No id: refused, naming the parameter.
  const ApiReply none = api.Start({{"study", 1}});
  CHECK(none.status == 400);
  CHECK_THAT(none.body["error"].get<std::string>(), Catch::StartsWith("entry.PROLIFIC_PID"));
  const ApiReply a = api.Start({{"study", 1}, {"entry", entry}});
  REQUIRE(a.status == 200);
  CHECK(a.body["stage"] == "comprehension");
  CHECK(a.body["page"].is_null());
  const std::string id = a.body["participant"];
  // Pages wait for the comprehension check; a wrong try is logged, a retry passes.
  const ApiReply early = api.Answer({{"participant", id}, {"page", 0}, {"answer", json()}});
  CHECK(early.status == 409);
  const ApiReply wrong = api.Comprehension({{"participant", id}, {"answers", json::array({0})}});
  CHECK(wrong.body["comprehension"]["passed"] == false);
  CHECK(wrong.body["comprehension"]["wrong"] == json::array({0}));
  CHECK(wrong.body["stage"] == "comprehension");
  const ApiReply right = api.Comprehension({{"participant", id}, {"answers", json::array({1})}});
  CHECK(right.body["comprehension"]["tries"] == 2);
  REQUIRE(right.body["stage"] == "pages");
  // A second entry with the same id is the same participant, never a second one.
  const ApiReply again = api.Start({{"study", 1}, {"entry", entry}});
  CHECK(again.body["participant"] == id);
  CHECK(again.body["resumed"] == true);
  CHECK(db.Participants().size() == 1);
  CHECK(db.FindParticipant(id)->external_id == "5f00aa");
  // Forced viewing: a clip that did not play to its end is refused.
  json state = right.body;
  json v = Viewing(state["page"]);
  v["plays"][1] = 0;
  const ApiReply unseen = api.Answer(
      {{"participant", id}, {"page", 0}, {"answer", AnswerFor(d, state["page"])}, {"viewing", v}});
  CHECK(unseen.status == 400);
  CHECK_THAT(unseen.body["error"].get<std::string>(), Catch::StartsWith("viewing.plays[1]"));
  // Every page; the code appears with the last answer, not before.
  const int pages = state["pages"];
  bool failed_one = false;
  for (int k = 0; k < pages; ++k) {
    CHECK(state["code"].is_null());
    CHECK(db.FindParticipant(id)->finished.empty());
    // One catch trial answered wrongly: below exclude_after_failed (2), no screen-out.
    const bool fail =
        !failed_one && state["page"]["kind"].get<std::string>().rfind("catch_", 0) == 0;
    failed_one = failed_one || fail;
    const ApiReply r = Submit(api, d, state, !fail);
    REQUIRE(r.status == 200);
    state = r.body;
  }
  CHECK(failed_one);
  CHECK(state["stage"] == "done");
  CHECK(state["outcome"] == "complete");
  CHECK(state["code"] == "C0MPL3TE");
  CHECK(state["redirect"] == "https://app.prolific.com/submissions/complete?cc=C0MPL3TE");
  CHECK(db.FailedChecks(id) == 1);
  // The resumed entry after finishing shows the finish again.
  CHECK(api.Start({{"study", 1}, {"entry", entry}}).body["stage"] == "done");
}

TEST_CASE("online study: two failed catch trials screen out and exclude at export") {
  const fs::path dir = test::TempDir("stylecost_online_screen");
  LabelDb db((dir / "people.sqlite").string());
  StudyDesign d = test::Design();
  d.run_dir = dir.string();
  OnlineStudyConfig c = Prolific();
  c.comprehension.clear();
  StudyApi api(d, c, &db);
  auto run = [&](const std::string& pid, bool pass_checks) {
    json s = api.Start({{"study", 1}, {"entry", {{"PROLIFIC_PID", pid}}}}).body;
    while (s["stage"] == "pages") {
      const ApiReply r = Submit(api, d, s, pass_checks);
      REQUIRE(r.status == 200);
      s = r.body;
    }
    return s;
  };
  const json good = run("good1", true);
  const json bad = run("bad1", false);
  CHECK(good["outcome"] == "complete");
  CHECK(bad["outcome"] == "screened_out");
  CHECK(bad["code"] == "SCR33N");
  CHECK(bad["redirect"] == "https://app.prolific.com/submissions/complete?cc=SCR33N");
  // Screened out at the second failed check: pages after it were never shown.
  CHECK(db.PagesAnswered(bad["participant"]) < bad["pages"].get<int>());
  const ExportSummary e = ExportStudies(d, db.path(), c);
  CHECK(e.study1_finished == 1);
  CHECK(e.excluded == 1);
  auto read = [&](const std::string& rel) {
    std::ifstream in(dir / rel);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  const std::string parts = read("human/participants.csv");
  CHECK_THAT(parts, Catch::Contains("good1") && Catch::Contains("bad1"));
  CHECK_THAT(parts, Catch::Contains(",screened_out,SCR33N,0,0,2,1,"));
  // The analysis files hold the included participant only, without catch or repeated pages.
  const std::string ratings = read("human/study1_ratings.csv");
  const int rows = static_cast<int>(std::count(ratings.begin(), ratings.end(), '\n')) - 1;
  const json plan = StudyPlan(d, 1, 1);
  int expected = 0;
  for (const auto& p : plan) expected += p["motions"].size() * d.styles.size();
  CHECK(rows == expected);
  const std::string checks = read("human/checks.csv");
  CHECK(std::count(checks.begin(), checks.end(), '\n') - 1 == 4);  // 2 each
  const std::string retest = read("human/retest.csv");
  CHECK(std::count(retest.begin(), retest.end(), '\n') - 1 == 1);  // good1's repeat
  CHECK_THAT(retest, Catch::EndsWith(",0.0000\n"));                // the same ratings both times
}

TEST_CASE("online study: a schema 1 database migrates and keeps its participants") {
  const fs::path dir = test::TempDir("stylecost_online_migrate");
  const std::string path = (dir / "people.sqlite").string();
  {
    sqlite3* db = nullptr;
    REQUIRE(sqlite3_open(path.c_str(), &db) == SQLITE_OK);
    const char* v1 =
        "CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);"
        "INSERT INTO meta VALUES('schema', '1');"
        "CREATE TABLE participants(id TEXT PRIMARY KEY, study INTEGER NOT NULL, number INTEGER "
        "NOT NULL, plan TEXT NOT NULL, started TEXT NOT NULL, finished TEXT, code TEXT, "
        "UNIQUE(study, number));"
        "CREATE TABLE study_answers(participant TEXT NOT NULL REFERENCES participants(id), page "
        "INTEGER NOT NULL, answer TEXT NOT NULL, time TEXT NOT NULL, PRIMARY KEY(participant, "
        "page));"
        "INSERT INTO participants VALUES('old', 1, 1, '[1]', '2026-01-01T00:00:00.000Z', NULL, "
        "NULL);"
        "INSERT INTO study_answers VALUES('old', 0, '{}', '2026-01-01T00:00:01.000Z');";
    REQUIRE(sqlite3_exec(db, v1, nullptr, nullptr, nullptr) == SQLITE_OK);
    sqlite3_close(db);
  }
  LabelDb db(path);
  const auto p = db.FindParticipant("old");
  REQUIRE(p);
  CHECK(p->entry == "{}");
  CHECK(p->external_id.empty());
  CHECK(db.PageAnswers().at(0).passed == -1);
  CHECK(db.NewParticipant(
              1, "new", [](int) { return "[]"; }, "pid", "{}")
            .number == 2);
  CHECK(db.NewParticipant(
              1, "other", [](int) { return "[]"; }, "pid", "{}")
            .id == "new");
  LabelDb reopened(path);  // version 2 now: opens as is
  CHECK(reopened.Participants().size() == 2);
}
