// learn/runner/anova: the paper's split-plot ANOVA of Study 1, its distributions (against scipy
// 1.10's values), Tukey HSD and Krippendorff's alpha (against Krippendorff's own worked example).
// The cross-check against statsmodels on a simulated paper.yaml study:
// tools/python/tests/test_anova.py.
#include "learn/runner/anova.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <random>

using namespace stylecost;
using nlohmann::json;

TEST_CASE("anova: F and studentized range tails agree with scipy") {
  // scipy.stats.f.sf and scipy.stats.studentized_range.sf (scipy 1.10.1).
  CHECK(FSurvival(3.0, 2, 10) == Approx(0.095367431640625).epsilon(1e-10));
  CHECK(FSurvival(160.96, 2, 448) == Approx(2.1011663600180873e-53).epsilon(1e-8));
  CHECK(FSurvival(2.03, 8, 448) == Approx(0.04154497978209027).epsilon(1e-10));  // the paper's
  CHECK(FSurvival(0.5, 4, 57) == Approx(0.7357953390777299).epsilon(1e-10));
  CHECK(StudentizedRangeSurvival(3.5, 3, 20) == Approx(0.055891849081749934).margin(1e-7));
  CHECK(StudentizedRangeSurvival(2.0, 2, 5) == Approx(0.21643722926968534).margin(1e-7));
  CHECK(StudentizedRangeSurvival(4.2, 3, 448) == Approx(0.008797997816670677).margin(1e-7));
  CHECK(StudentizedRangeSurvival(1.0, 4, 30) == Approx(0.8934831312692113).margin(1e-7));
  CHECK(StudentizedRangeSurvival(6.0, 4, 20) == Approx(0.0020806432556329524).epsilon(1e-4));
  // The tail, relative: a Tukey p of paper.yaml's cost pairs. 2.2340985361584434e-12 is
  // scipy.integrate.quad (relative 1e-8) on the same double integral; scipy's own
  // studentized_range.sf says 2.074e-12 here, 7% off in the tail.
  CHECK(StudentizedRangeSurvival(10.44, 3, 456) == Approx(2.2340985361584434e-12).epsilon(1e-6));
}

TEST_CASE("anova: Krippendorff's alpha reproduces his worked example") {
  // Krippendorff (2011), "Computing Krippendorff's alpha-reliability", 4 observers x 12 units
  // with missing values: interval alpha 0.849 (nominal 0.743).
  const std::vector<std::vector<double>> units = {
      {1, 1, 1},    {2, 2, 3, 2}, {3, 3, 3, 3}, {3, 3, 3, 3}, {2, 2, 2, 2}, {1, 2, 3, 4},
      {4, 4, 4, 4}, {1, 1, 2, 1}, {2, 2, 2, 2}, {5, 5, 5},    {1, 1},       {3}};
  CHECK(KrippendorffAlphaInterval(units) == Approx(0.8491071428571428).epsilon(1e-12));
  CHECK(std::round(KrippendorffAlphaInterval(units) * 1000) == 849);
  CHECK(std::isnan(KrippendorffAlphaInterval({{4, 4}, {4, 4, 4}})));  // no variation
  CHECK(KrippendorffAlphaInterval({{1, 7}, {7, 1}}) < 0);             // worse than chance
}

TEST_CASE("anova: a split-plot design finds the cost effect it was built with and no other") {
  // 3 tasks x 8 participants; cost adds 0 / 1 / 1.5, participants their own offset; noise 0.3.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0, 0.3), offset(0, 1);
  StudyRows rows;
  const std::vector<std::string> styles = {"happy", "sad"}, costs = {"featurized", "neural", "ssd"};
  const std::vector<std::string> tasks = {"carry", "place", "handover"};
  for (int p = 1; p <= 24; ++p) {
    const double b = offset(rng);
    for (const auto& s : styles)
      for (size_t c = 0; c < costs.size(); ++c)
        for (const char* inst : {"i1", "i2"}) {
          const double y = 4 + b + (c == 0 ? 1.5 : c == 1 ? 1.0 : 0.0) + noise(rng);
          rows.ratings.push_back({p, tasks[p % 3], inst, s, costs[c], costs[c] == "ssd" ? "" : s, s,
                                  static_cast<int>(std::lround(y * 4))});  // a fine scale
        }
  }
  // A participant without one cell is left out, not a crash.
  rows.ratings.push_back({99, "carry", "i1", "happy", "ssd", "", "happy", 12});
  const json a = Study1Anova(rows, styles, costs);
  REQUIRE(a.contains("effects"));
  CHECK(a["participants"] == 24);
  CHECK(a["left_out"] == 1);
  CHECK(a["residual"]["df"] == (24 - 3) * (2 * 3 - 1));
  std::map<std::string, json> e;
  for (const auto& x : a["effects"]) e[x["effect"]] = x;
  CHECK(e["cost"]["df"] == 2);
  CHECK(e["cost"]["p"].get<double>() < 1e-10);
  CHECK(e["task"]["df_error"] == 21);  // participants within task
  for (const char* k : {"style", "cost x style", "task x cost x style"})
    CHECK(e[k]["p"].get<double>() > 0.001);
  // Tukey: both learned costs above SSD, featurized above neural.
  for (const auto& t : a["tukey_cost"]) {
    CHECK(t["p"].get<double>() < 0.01);
    CHECK(t["difference"].get<double>() > 0);
  }
}
