// The studies' statistics (learn/runner/study_stats) against scipy 1.10, Debian's, as an
// independent implementation: random paired differences with and without ties and zeros, small
// and large samples; binomial tails; Holm's correction.
#include "learn/runner/study_stats.h"

#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "tests/test_util.h"

namespace stylecost {
namespace {

namespace fs = std::filesystem;

// Runs a Python snippet with Debian's python3 (scipy) on JSON input; returns its JSON output.
nlohmann::json Scipy(const std::string& code, const nlohmann::json& in) {
  const fs::path d = test::TempDir("stylecost_scipy_check");
  const std::string py = test::WriteText(d, "check.py", code);
  const std::string inp = test::WriteText(d, "in.json", in.dump());
  const std::string cmd = "/usr/bin/python3 " + py + " " + inp + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p);
  std::string out;
  char buf[4096];
  while (fgets(buf, sizeof buf, p)) out += buf;
  REQUIRE(pclose(p) == 0);
  return nlohmann::json::parse(out);
}

TEST_CASE("Wilcoxon signed-rank and binomial tests equal scipy's") {
  std::mt19937_64 rng(7);
  nlohmann::json cases = nlohmann::json::array();
  std::vector<std::vector<double>> diffs;
  for (int k = 0; k < 60; ++k) {
    const int n = std::vector<int>{3, 8, 15, 30, 50, 51, 80}[k % 7];
    std::vector<double> d;
    for (int i = 0; i < n; ++i) {
      // Integer-valued means of 1..7 ratings: many ties; every third case with zeros.
      double x = std::uniform_int_distribution<int>(-4, 6)(rng) / 2.0;
      if (k % 3 != 0 && x == 0) x = 0.5;
      if (k % 5 == 4) x += std::normal_distribution<double>(0, 0.01)(rng);  // no ties
      d.push_back(x);
    }
    if (std::all_of(d.begin(), d.end(), [](double x) { return x == 0; })) d[0] = 1;
    diffs.push_back(d);
    cases.push_back(d);
  }
  const nlohmann::json ref = Scipy(R"(
import json, sys, warnings
from scipy import stats
warnings.simplefilter("ignore")
out = []
for d in json.load(open(sys.argv[1])):
    r = stats.wilcoxon(d, alternative="greater", zero_method="wilcox")
    out.append([float(r.statistic), float(r.pvalue)])
bino = [float(stats.binomtest(k, n, p, alternative="greater").pvalue)
        for k, n, p in [(0, 10, 0.3), (5, 10, 1/3), (20, 30, 1/3), (30, 30, 0.5), (12, 60, 1/3)]]
print(json.dumps({"wilcoxon": out, "binom": bino}))
)",
                                   cases);
  for (size_t k = 0; k < diffs.size(); ++k) {
    INFO("case " << k << " n " << diffs[k].size());
    const SignedRankTest t = WilcoxonGreater(diffs[k]);
    REQUIRE(t.has_statistic);
    CHECK(t.statistic == Approx(ref["wilcoxon"][k][0].get<double>()));
    CHECK(t.p == Approx(ref["wilcoxon"][k][1].get<double>()).epsilon(1e-9).margin(1e-14));
  }
  const std::vector<std::tuple<int, int, double>> b{
      {0, 10, 0.3}, {5, 10, 1.0 / 3}, {20, 30, 1.0 / 3}, {30, 30, 0.5}, {12, 60, 1.0 / 3}};
  for (size_t i = 0; i < b.size(); ++i) {
    const auto [k, n, p] = b[i];
    CHECK(BinomialGreater(k, n, p) == Approx(ref["binom"][i].get<double>()).epsilon(1e-9));
  }
  // No differences, or all zero: no statistic, p = 1.
  CHECK_FALSE(WilcoxonGreater({}).has_statistic);
  CHECK(WilcoxonGreater({0, 0, 0}).p == 1);
}

TEST_CASE("Holm's correction: step-down, monotone, capped at 1, in the input order") {
  const std::vector<double> adj = Holm({0.04, 0.01, 0.03, 0.5});
  CHECK(adj[1] == Approx(0.04));  // 4 x 0.01
  CHECK(adj[2] == Approx(0.09));  // 3 x 0.03
  CHECK(adj[0] == Approx(0.09));  // max(2 x 0.04, 0.09)
  CHECK(adj[3] == Approx(0.5));
  CHECK(Holm({0.9, 0.8})[0] == 1.0);
}

TEST_CASE("Study rows read back from the CSV files, and a bad row names file and line") {
  const fs::path d = test::TempDir("stylecost_study_rows");
  test::WriteText(d, "study1_ratings.csv",
                  "participant,task,instance,group_style,cost,motion_style,rated_style,rating\n"
                  "1,carry,a,sad,ssd,,sad,3\n2,carry,a,sad,featurized,sad,sad,6\n");
  test::WriteText(d, "study1_choices.csv",
                  "participant,task,instance,style,chosen_cost\n1,carry,a,sad,featurized\n");
  test::WriteText(d, "study2_ranks.csv",
                  "participant,task,instance,set_cost,ranked_style,motion_cost,motion_style,"
                  "position,score\n1,carry,a,featurized,sad,featurized,sad,1,2\n");
  const StudyRows r = ReadStudyRows(d.string());
  REQUIRE(r.ratings.size() == 2);
  CHECK(r.ratings[1].rating == 6);
  CHECK(r.ratings[0].motion_style.empty());
  const nlohmann::json s = StudySummaries(r, {"sad"}, {"featurized", "ssd"});
  CHECK(s["study1"]["style_rating"][0]["mean"] == 6.0);
  CHECK(s["study1"]["forced_choice"][0]["fraction"] == 1.0);
  CHECK(s["study2"]["ranking_score"][0]["mean"] == 2.0);
  test::WriteText(d, "study1_choices.csv",
                  "participant,task,instance,style,chosen_cost\nx,carry,a,sad,ssd\n");
  CHECK_THROWS_WITH(ReadStudyRows(d.string()),
                    Catch::Contains("study1_choices.csv:2: participant: expected an integer"));
}

}  // namespace
}  // namespace stylecost
