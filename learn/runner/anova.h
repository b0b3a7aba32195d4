// The paper's analysis of Study 1 (Section IV-A): "a fully factorial repeated measures ANOVA with
// cost type, style, and task as factors and user id as a random effect", with Tukey HSD
// post-hocs, beside the Wilcoxon/Holm tests of study_stats.h; and the agreement between
// participants (Krippendorff's alpha) of the ratings.
//
// The response is a participant's rating of a motion on the style its group asks about (the
// paper's "style rating"), averaged over the held-out instances into one value per participant,
// style and cost. Task is between participants (each sees one task), cost and style within. The
// participant as a random intercept makes this a split-plot ANOVA: task is tested against
// participants within task, every within effect against the pooled residual (the paper's
// F(2, 448) for cost type: 59 participants, (59 - 3) x (3 x 3 - 1) = 448). Sums of squares are
// sequential (type I) in the order task, participant, cost, style, task:cost, task:style,
// cost:style, task:cost:style, by least squares on indicator columns; with as many participants
// per task and every cell present (the paper's design) every type of sums of squares agrees.
// Participants missing a cell are left out (counted). Checked against statsmodels' OLS and
// scipy in tools/python/tests/test_anova.py.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "learn/runner/study_stats.h"

namespace stylecost {

struct AnovaData {  // one observation per participant and cell
  std::vector<double> y;
  std::vector<int> participant, task, cost, style;  // level indices
  int tasks = 0, costs = 0, styles = 0, participants = 0;
};

// {"effects": [{effect, df, df_error, ss, ms, F, p}], "residual": {df, ss, ms},
//  "participants", "left_out", "tukey_cost": [{a, b, mean_a, mean_b, difference, q, p}],
//  "response", "method"}; an empty object when there are too few participants.
nlohmann::json Study1Anova(const StudyRows& rows, const std::vector<std::string>& styles,
                           const std::vector<std::string>& costs);
nlohmann::json SplitPlotAnova(const AnovaData& d, const std::vector<std::string>& cost_names);

// Krippendorff's alpha, interval metric: units[u] holds the values coders gave unit u (units
// with fewer than two values are not pairable and ignored). NaN when nothing is pairable or
// every value is the same.
double KrippendorffAlphaInterval(const std::vector<std::vector<double>>& units);
// Per rated style: the participants' ratings of each motion (a participant's ratings of one
// motion on several pages averaged) -> {style: {alpha, units, values}}.
nlohmann::json RatingAgreement(const StudyRows& rows, const std::vector<std::string>& styles);

// P(F > f) for F(d1, d2); P(Q > q) for the studentized range of k means with df degrees of
// freedom (numerical integration without cancellation in the tail: |error| < 1e-7, and within
// 1e-3 relative down to 1e-12).
double FSurvival(double f, double d1, double d2);
double StudentizedRangeSurvival(double q, int k, double df);

}  // namespace stylecost
