// The one owner of the studies' statistics (simulated participants, and people's answers from
// `stylecost study --export`): the summaries in metrics.json's layout (means with standard
// errors, forced-choice fractions) and the tests of stats.json (one-sided Wilcoxon signed-rank
// tests per participant, binomial tests of the forced choice, Holm's correction).
// tools/cli/report.py only plots them.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "learn/runner/simulated_study.h"

namespace stylecost {

struct StudyRows {
  std::vector<RatingRow> ratings;
  std::vector<ChoiceRow> choices;
  std::vector<RankRow> ranks;
};

// {"study1": {"style_rating": [...], "forced_choice": [...]}, "study2": {"ranking_score": [...]}}
// per style and cost (costs: the learned ones and "ssd"). A style rating is the rating on the
// style the motion's cost was learned for; SSD motions are rated in every style's group, on that
// group's style.
nlohmann::json StudySummaries(const StudyRows& rows, const std::vector<std::string>& styles,
                              const std::vector<std::string>& costs);

// Every test, learned cost against SSD, with Holm-adjusted p-values (alpha 0.05).
nlohmann::json StudyTests(const StudyRows& rows, const std::vector<std::string>& styles,
                          const std::vector<std::string>& learned);

// Reads DIR/study1_ratings.csv, study1_choices.csv and study2_ranks.csv (as the runner and the
// human export write them). Throws InputError naming the file and line of a bad row.
StudyRows ReadStudyRows(const std::string& dir);

// The tests' building blocks, as scipy 1.10 computes them (checked against it in the tests).
struct SignedRankTest {
  int n = 0;  // differences given (zeros included)
  double mean_difference = 0;
  bool has_statistic = false;  // false: no differences, or all zero (p = 1)
  double statistic = 0;        // sum of the ranks of the positive differences
  double p = 1;
};
// One-sided (differences > 0), zeros dropped ("wilcox"); exact null distribution for n <= 50
// without zeros (tied ranks truncated to an integer, as scipy does), else the normal
// approximation with the tie correction and no continuity correction.
SignedRankTest WilcoxonGreater(const std::vector<double>& diffs);
// P(X >= k), X ~ Binomial(n, p).
double BinomialGreater(int k, int n, double p);
// Holm-Bonferroni adjusted p-values, in the input order.
std::vector<double> Holm(const std::vector<double>& p);

}  // namespace stylecost
