#include "learn/runner/anova.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <tuple>

namespace stylecost {
using nlohmann::json;

namespace {

// Lentz's continued fraction of the incomplete beta function (Numerical Recipes' betacf).
double BetaContinuedFraction(double a, double b, double x) {
  const double tiny = 1e-300;
  double c = 1, d = 1 - (a + b) * x / (a + 1);
  if (std::abs(d) < tiny) d = tiny;
  d = 1 / d;
  double h = d;
  for (int m = 1; m <= 10000; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((a + m2 - 1) * (a + m2));
    d = 1 + aa * d;
    d = std::abs(d) < tiny ? tiny : d;
    c = 1 + aa / c;
    c = std::abs(c) < tiny ? tiny : c;
    d = 1 / d;
    h *= d * c;
    aa = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1));
    d = 1 + aa * d;
    d = std::abs(d) < tiny ? tiny : d;
    c = 1 + aa / c;
    c = std::abs(c) < tiny ? tiny : c;
    d = 1 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1) < 1e-16) break;
  }
  return h;
}

// The regularized incomplete beta function I_x(a, b).
double IncompleteBeta(double a, double b, double x) {
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  const double front = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) +
                                a * std::log(x) + b * std::log1p(-x));
  if (x < (a + 1) / (a + b + 2)) return front * BetaContinuedFraction(a, b, x) / a;
  return 1 - front * BetaContinuedFraction(b, a, 1 - x) / b;
}

// Composite Simpson on [a, b] with n (even) intervals.
template <class F>
double Simpson(const F& f, double a, double b, int n) {
  const double h = (b - a) / n;
  double s = f(a) + f(b);
  for (int i = 1; i < n; ++i) s += (i % 2 ? 4 : 2) * f(a + i * h);
  return s * h / 3;
}

// P(range of k standard normals > w), without cancellation in the tail: with x the smallest,
// Q(x) = 1 - Phi(x) and b = Q(x) - Q(x + w),
//   P(R > w) = k int phi(x) (Q(x)^(k-1) - b^(k-1)) dx
//            = k int phi(x) Q(x + w) sum_j Q(x)^j b^(k-2-j) dx.
double RangeSurvival(double w, int k) {
  if (w <= 0) return 1;
  auto q = [](double x) { return 0.5 * std::erfc(x / std::sqrt(2.0)); };
  // The integrand peaks near x = -w / 2 (width ~0.7) for large w.
  const double lo = std::min(-8.5, -0.5 * w - 8.5), hi = 8.5;
  const int n = 2 * static_cast<int>(std::ceil((hi - lo) / 0.06));
  const double v = Simpson(
      [&](double x) {
        const double a = q(x), tail = q(x + w), b = std::max(0.0, a - tail);
        double sum = 0, ap = 1;
        for (int j = 0; j <= k - 2; ++j, ap *= a) sum += ap * std::pow(b, k - 2 - j);
        return std::exp(-0.5 * x * x) / std::sqrt(2 * M_PI) * tail * sum;
      },
      lo, hi, n);
  return std::clamp(k * v, 0.0, 1.0);
}

// The residual sum of squares and rank of least squares on X.
std::pair<double, int> Fit(const Eigen::MatrixXd& x, const Eigen::VectorXd& y) {
  // Indicator columns are collinear (a cell's columns span its factors' main effects): a
  // rank-revealing, minimum-norm least squares.
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod;
  cod.setThreshold(1e-10);
  cod.compute(x);
  const Eigen::VectorXd beta = cod.solve(y);
  return {(y - x * beta).squaredNorm(), static_cast<int>(cod.rank())};
}

// Indicator columns of the cells of the given factors (each row's level per factor).
Eigen::MatrixXd Cells(const std::vector<const std::vector<int>*>& factors,
                      const std::vector<int>& levels) {
  const int n = static_cast<int>(factors[0]->size());
  int cells = 1;
  for (int l : levels) cells *= l;
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n, cells);
  for (int i = 0; i < n; ++i) {
    int c = 0;
    for (size_t f = 0; f < factors.size(); ++f) c = c * levels[f] + (*factors[f])[i];
    m(i, c) = 1;
  }
  return m;
}

}  // namespace

double FSurvival(double f, double d1, double d2) {
  if (!(f > 0)) return 1;
  return IncompleteBeta(d2 / 2, d1 / 2, d2 / (d2 + d1 * f));
}

double StudentizedRangeSurvival(double q, int k, double df) {
  if (!(q > 0)) return 1;
  // s = sqrt(chi2_df / df): log density, integrated over u = log s around its mode.
  const double c = 0.5 * df * std::log(df) - std::lgamma(0.5 * df) - (0.5 * df - 1) * std::log(2.0);
  const double mode = 0.5 * std::log(std::max(df - 1, 0.5) / df);
  const double sd = std::max(1 / std::sqrt(2 * df), 0.05);
  auto integrand = [&](double u) {
    const double s = std::exp(u);
    // f(s) ds = f(s) s du
    return std::exp(c + (df - 1) * u - 0.5 * df * s * s + u) * RangeSurvival(q * s, k);
  };
  // Far in the tail the mass moves to small s: the range reaches 30 sd below the mode.
  return std::clamp(Simpson(integrand, mode - 30 * sd - 3 / std::sqrt(df), mode + 10 * sd, 800),
                    0.0, 1.0);
}

json SplitPlotAnova(const AnovaData& d, const std::vector<std::string>& cost_names) {
  const int n = static_cast<int>(d.y.size());
  if (d.participants <= d.tasks || n == 0) return json::object();
  const Eigen::VectorXd y = Eigen::Map<const Eigen::VectorXd>(d.y.data(), n);
  using F = const std::vector<int>*;
  struct Term {
    const char* name;
    std::vector<F> factors;
    std::vector<int> levels;
    bool between;
  };
  const std::vector<Term> terms = {
      {"task", {&d.task}, {d.tasks}, true},
      {"participant", {&d.participant}, {d.participants}, true},
      {"cost", {&d.cost}, {d.costs}, false},
      {"style", {&d.style}, {d.styles}, false},
      {"task x cost", {&d.task, &d.cost}, {d.tasks, d.costs}, false},
      {"task x style", {&d.task, &d.style}, {d.tasks, d.styles}, false},
      {"cost x style", {&d.cost, &d.style}, {d.costs, d.styles}, false},
      {"task x cost x style", {&d.task, &d.cost, &d.style}, {d.tasks, d.costs, d.styles}, false}};
  Eigen::MatrixXd x = Eigen::MatrixXd::Ones(n, 1);
  auto [rss, rank] = Fit(x, y);
  std::vector<std::tuple<std::string, int, double, bool>> ss;  // name, df, ss, between
  for (const Term& t : terms) {
    const Eigen::MatrixXd cols = Cells(t.factors, t.levels);
    Eigen::MatrixXd nx(n, x.cols() + cols.cols());
    nx << x, cols;
    x = std::move(nx);
    const auto [r, k] = Fit(x, y);
    ss.emplace_back(t.name, k - rank, std::max(0.0, rss - r), t.between);
    rss = r;
    rank = k;
  }
  const int df_res = n - rank;
  const double ms_res = df_res > 0 ? rss / df_res : std::numeric_limits<double>::quiet_NaN();
  const auto& [pname, df_part, ss_part, pb] = ss[1];
  const double ms_part = df_part > 0 ? ss_part / df_part : std::numeric_limits<double>::quiet_NaN();
  json effects = json::array();
  for (const auto& [name, df, s, between] : ss) {
    if (name == "participant" || df == 0) continue;
    const double ms = s / df;
    const double ms_err = between ? ms_part : ms_res;
    const int df_err = between ? df_part : df_res;
    const double f = ms / ms_err;
    effects.push_back({{"effect", name},
                       {"df", df},
                       {"df_error", df_err},
                       {"ss", s},
                       {"ms", ms},
                       {"F", f},
                       {"p", FSurvival(f, df, df_err)},
                       {"error", between ? "participants within task" : "residual"}});
  }
  // Tukey HSD of the cost types (marginal means over participants and styles; the pooled
  // residual as the error, as the mixed model has it).
  json tukey = json::array();
  std::vector<double> sum(d.costs, 0);
  std::vector<int> count(d.costs, 0);
  for (int i = 0; i < n; ++i) {
    sum[d.cost[i]] += d.y[i];
    ++count[d.cost[i]];
  }
  for (int a = 0; a < d.costs; ++a)
    for (int b = a + 1; b < d.costs; ++b) {
      const double ma = sum[a] / count[a], mb = sum[b] / count[b];
      const double se = std::sqrt(0.5 * ms_res * (1.0 / count[a] + 1.0 / count[b]));
      const double q = std::abs(ma - mb) / se;
      tukey.push_back({{"a", cost_names[a]},
                       {"b", cost_names[b]},
                       {"mean_a", ma},
                       {"mean_b", mb},
                       {"difference", ma - mb},
                       {"q", q},
                       {"p", StudentizedRangeSurvival(q, d.costs, df_res)}});
    }
  return {{"effects", effects},
          {"participant_ss", {{"df", df_part}, {"ss", ss_part}}},
          {"residual", {{"df", df_res}, {"ss", rss}, {"ms", ms_res}}},
          {"participants", d.participants},
          {"observations", n},
          {"tukey_cost", tukey}};
}

json Study1Anova(const StudyRows& rows, const std::vector<std::string>& styles,
                 const std::vector<std::string>& costs) {
  // participant -> task; (participant, style, cost) -> ratings over instances.
  std::map<int, std::string> task_of;
  std::map<std::tuple<int, std::string, std::string>, std::pair<double, int>> cell;
  for (const RatingRow& r : rows.ratings) {
    task_of[r.participant] = r.task;
    if (r.rated_style != r.group_style) continue;
    auto& c = cell[{r.participant, r.group_style, r.cost}];
    c.first += r.rating;
    c.second += 1;
  }
  std::vector<std::string> tasks;
  for (const auto& [p, t] : task_of)
    if (std::find(tasks.begin(), tasks.end(), t) == tasks.end()) tasks.push_back(t);
  std::sort(tasks.begin(), tasks.end());
  AnovaData d;
  d.tasks = static_cast<int>(tasks.size());
  d.costs = static_cast<int>(costs.size());
  d.styles = static_cast<int>(styles.size());
  int left_out = 0;
  for (const auto& [p, t] : task_of) {
    bool complete = true;
    for (const auto& s : styles)
      for (const auto& c : costs) complete = complete && cell.count({p, s, c});
    if (!complete) {
      ++left_out;
      continue;
    }
    const int pi = d.participants++;
    const int ti = static_cast<int>(std::find(tasks.begin(), tasks.end(), t) - tasks.begin());
    for (int si = 0; si < d.styles; ++si)
      for (int ci = 0; ci < d.costs; ++ci) {
        const auto& [s, k] = cell[{p, styles[si], costs[ci]}];
        d.y.push_back(s / k);
        d.participant.push_back(pi);
        d.task.push_back(ti);
        d.style.push_back(si);
        d.cost.push_back(ci);
      }
  }
  json out = SplitPlotAnova(d, costs);
  if (out.empty()) return out;
  out["left_out"] = left_out;
  out["tasks"] = tasks;
  out["response"] =
      "a participant's rating of each motion on the style its group asks about, averaged over "
      "the held-out instances (one value per participant, style and cost)";
  out["method"] =
      "split-plot ANOVA (participant as a random intercept): task against participants within "
      "task, within effects against the pooled residual; sequential sums of squares; Tukey HSD "
      "of the cost types with the residual's mean square";
  return out;
}

double KrippendorffAlphaInterval(const std::vector<std::vector<double>>& units) {
  double n = 0, observed = 0;
  std::vector<double> all;
  for (const auto& u : units) {
    const int m = static_cast<int>(u.size());
    if (m < 2) continue;
    double s = 0;
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m; ++j) s += (u[i] - u[j]) * (u[i] - u[j]);
    observed += s / (m - 1);
    n += m;
    all.insert(all.end(), u.begin(), u.end());
  }
  if (n < 2) return std::numeric_limits<double>::quiet_NaN();
  // Expected disagreement over every pair of pairable values: sum_ij (v_i - v_j)^2 =
  // 2 n sum v^2 - 2 (sum v)^2.
  double s1 = 0, s2 = 0;
  for (double v : all) {
    s1 += v;
    s2 += v * v;
  }
  const double expected = (2 * n * s2 - 2 * s1 * s1) / (n * (n - 1));
  if (!(expected > 0)) return std::numeric_limits<double>::quiet_NaN();
  return 1 - (observed / n) / expected;
}

json RatingAgreement(const StudyRows& rows, const std::vector<std::string>& styles) {
  json out = json::object();
  for (const std::string& s : styles) {
    // motion -> participant -> ratings on s
    std::map<std::string, std::map<int, std::pair<double, int>>> by;
    for (const RatingRow& r : rows.ratings) {
      if (r.rated_style != s) continue;
      auto& v = by[r.task + "/" + r.instance + "/" + r.cost + "/" + r.motion_style][r.participant];
      v.first += r.rating;
      v.second += 1;
    }
    std::vector<std::vector<double>> units;
    int values = 0;
    for (const auto& [motion, per] : by) {
      units.emplace_back();
      for (const auto& [p, v] : per) units.back().push_back(v.first / v.second);
      values += static_cast<int>(per.size());
    }
    const double a = KrippendorffAlphaInterval(units);
    out[s] = {{"alpha", std::isfinite(a) ? json(a) : json(nullptr)},
              {"units", units.size()},
              {"values", values}};
  }
  return out;
}

}  // namespace stylecost
