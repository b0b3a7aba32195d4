#include "learn/runner/study_stats.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numeric>
#include <set>
#include <sstream>
#include <tuple>

#include "core/error.h"

namespace stylecost {
namespace {

using nlohmann::json;

std::pair<double, double> MeanSe(const std::vector<double>& v) {
  double m = 0, s = 0;
  for (double x : v) m += x;
  m /= std::max<size_t>(1, v.size());
  for (double x : v) s += (x - m) * (x - m);
  const double se = v.size() > 1 ? std::sqrt(s / (v.size() - 1) / v.size()) : 0;
  return {m, se};
}

double Mean(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0) / v.size();
}

// Average ranks (1-based) of |d|, ties sharing their mean rank; also the sizes of tie groups.
std::vector<double> AbsRanks(const std::vector<double>& d, std::vector<int>* ties) {
  std::vector<size_t> idx(d.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(),
                   [&](size_t a, size_t b) { return std::abs(d[a]) < std::abs(d[b]); });
  std::vector<double> r(d.size());
  for (size_t i = 0; i < idx.size();) {
    size_t j = i;
    while (j + 1 < idx.size() && std::abs(d[idx[j + 1]]) == std::abs(d[idx[i]])) ++j;
    for (size_t k = i; k <= j; ++k) r[idx[k]] = 0.5 * (i + j) + 1;
    if (j > i) ties->push_back(static_cast<int>(j - i + 1));
    i = j + 1;
  }
  return r;
}

// Number of subsets of {1..n} per rank sum, over 2^n: the exact null distribution.
std::vector<double> SignedRankPmf(int n) {
  std::vector<double> c(n * (n + 1) / 2 + 1, 0.0);
  c[0] = 1;
  for (int k = 1; k <= n; ++k)
    for (int s = static_cast<int>(c.size()) - 1; s >= k; --s) c[s] += c[s - k];
  const double total = std::ldexp(1.0, n);
  for (double& x : c) x /= total;
  return c;
}

// Key of per-participant values: (participant, style, cost).
using Key = std::tuple<int, std::string, std::string>;
using Values = std::map<Key, std::vector<double>>;

bool Has(const Values& v, const Key& k) {
  const auto it = v.find(k);
  return it != v.end() && !it->second.empty();
}

json TestRow(const SignedRankTest& t) {
  json j = {{"n", t.n},
            {"mean_difference", t.n ? json(t.mean_difference) : json(nullptr)},
            {"statistic", t.has_statistic ? json(t.statistic) : json(nullptr)},
            {"p", t.p}};
  return j;
}

// Per style and learned cost: each participant's mean value minus SSD's, tested > 0.
void LearnedVsSsd(const Values& values, const std::vector<int>& participants,
                  const std::vector<std::string>& styles, const std::vector<std::string>& learned,
                  int study, const std::string& measure, json* tests) {
  for (const auto& s : styles)
    for (const auto& c : learned) {
      std::vector<double> diffs;
      for (int p : participants)
        if (Has(values, {p, s, c}) && Has(values, {p, s, "ssd"}))
          diffs.push_back(Mean(values.at({p, s, c})) - Mean(values.at({p, s, "ssd"})));
      json t = TestRow(WilcoxonGreater(diffs));
      t.update({{"study", study},
                {"measure", measure},
                {"style", s},
                {"cost", c},
                {"test", "Wilcoxon signed-rank, one-sided (learned > SSD), per participant"}});
      tests->push_back(t);
    }
}

// Study 1 pooled over styles: each participant's mean difference across the styles.
void PooledStyleRating(const Values& per, const std::vector<int>& participants,
                       const std::vector<std::string>& styles,
                       const std::vector<std::string>& learned, json* tests) {
  for (const auto& c : learned) {
    std::vector<double> diffs;
    for (int p : participants) {
      std::vector<double> d;
      for (const auto& s : styles)
        if (Has(per, {p, s, c}) && Has(per, {p, s, "ssd"}))
          d.push_back(Mean(per.at({p, s, c})) - Mean(per.at({p, s, "ssd"})));
      if (!d.empty()) diffs.push_back(Mean(d));
    }
    json t = TestRow(WilcoxonGreater(diffs));
    t.update({{"study", 1},
              {"measure", "style rating"},
              {"style", "all"},
              {"cost", c},
              {"test",
               "Wilcoxon signed-rank, one-sided (learned > SSD), per participant, mean over "
               "styles"}});
    tests->push_back(t);
  }
}

void ForcedChoice(const StudyRows& rows, const std::vector<std::string>& styles,
                  const std::vector<std::string>& learned, json* tests) {
  const int options = static_cast<int>(learned.size()) + 1;
  for (const auto& s : styles)
    for (const auto& c : learned) {
      int k = 0, n = 0;
      for (const ChoiceRow& r : rows.choices)
        if (r.style == s) {
          ++n;
          k += r.chosen_cost == c;
        }
      tests->push_back({{"study", 1},
                        {"measure", "forced choice"},
                        {"style", s},
                        {"cost", c},
                        {"n", n},
                        {"chosen", k},
                        {"fraction", n ? json(double(k) / n) : json(nullptr)},
                        {"p", n ? BinomialGreater(k, n, 1.0 / options) : 1.0},
                        {"test", "binomial, one-sided (chosen more often than 1/" +
                                     std::to_string(options) + ")"}});
    }
}

std::vector<int> Sorted(std::set<int> s) { return std::vector<int>(s.begin(), s.end()); }

}  // namespace

SignedRankTest WilcoxonGreater(const std::vector<double>& diffs) {
  SignedRankTest t;
  t.n = static_cast<int>(diffs.size());
  if (diffs.empty()) return t;
  t.mean_difference = Mean(diffs);
  std::vector<double> d;
  for (double x : diffs)
    if (x != 0) d.push_back(x);
  if (d.empty()) return t;
  const bool exact = diffs.size() <= 50 && d.size() == diffs.size();
  std::vector<int> ties;
  const std::vector<double> r = AbsRanks(d, &ties);
  double r_plus = 0;
  for (size_t i = 0; i < d.size(); ++i)
    if (d[i] > 0) r_plus += r[i];
  t.has_statistic = true;
  t.statistic = r_plus;
  const double n = static_cast<double>(d.size());
  if (exact) {
    const std::vector<double> pmf = SignedRankPmf(static_cast<int>(d.size()));
    double p = 0;
    for (size_t s = static_cast<size_t>(r_plus); s < pmf.size(); ++s) p += pmf[s];
    t.p = std::clamp(p, 0.0, 1.0);
  } else {
    double se = n * (n + 1) * (2 * n + 1);
    for (int k : ties) se -= 0.5 * k * (double(k) * k - 1);
    se = std::sqrt(se / 24);
    const double z = (r_plus - n * (n + 1) * 0.25) / se;
    t.p = 0.5 * std::erfc(z / std::sqrt(2.0));
  }
  return t;
}

double BinomialGreater(int k, int n, double p) {
  if (k <= 0) return 1.0;
  if (k > n) return 0.0;
  double s = 0;
  for (int i = k; i <= n; ++i)
    s += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) +
                  i * std::log(p) + (n - i) * std::log1p(-p));
  return std::min(1.0, s);
}

std::vector<double> Holm(const std::vector<double>& p) {
  std::vector<size_t> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return p[a] < p[b]; });
  std::vector<double> adj(p.size());
  double running = 0;
  for (size_t rank = 0; rank < order.size(); ++rank) {
    running = std::max(running, std::min(1.0, (p.size() - rank) * p[order[rank]]));
    adj[order[rank]] = running;
  }
  return adj;
}

json StudySummaries(const StudyRows& rows, const std::vector<std::string>& styles,
                    const std::vector<std::string>& costs) {
  json out;
  for (const auto& s : styles) {
    int groups = 0;
    for (const ChoiceRow& r : rows.choices) groups += r.style == s;
    for (const auto& c : costs) {
      std::vector<double> v, sc;
      for (const RatingRow& r : rows.ratings)
        if (r.group_style == s && r.cost == c && r.rated_style == s) v.push_back(r.rating);
      int chosen = 0;
      for (const ChoiceRow& r : rows.choices) chosen += r.style == s && r.chosen_cost == c;
      for (const RankRow& r : rows.ranks)
        if (r.ranked_style == s &&
            ((c == "ssd" && r.motion_cost == "ssd") ||
             (c != "ssd" && r.set_cost == c && r.motion_cost == c && r.motion_style == s)))
          sc.push_back(r.score);
      const auto [m, se] = MeanSe(v);
      const auto [m2, se2] = MeanSe(sc);
      out["study1"]["style_rating"].push_back(
          {{"style", s}, {"cost", c}, {"mean", m}, {"se", se}, {"n", v.size()}});
      out["study1"]["forced_choice"].push_back(
          {{"style", s},
           {"cost", c},
           {"fraction", groups ? double(chosen) / groups : 0.0},
           {"chosen", chosen},
           {"n", groups}});
      out["study2"]["ranking_score"].push_back(
          {{"style", s}, {"cost", c}, {"mean", m2}, {"se", se2}, {"n", sc.size()}});
    }
  }
  return out;
}

json StudyTests(const StudyRows& rows, const std::vector<std::string>& styles,
                const std::vector<std::string>& learned) {
  Values per, sc;
  std::set<int> p1, p2;
  for (const RatingRow& r : rows.ratings) {
    p1.insert(r.participant);
    if (r.rated_style == r.group_style)
      per[{r.participant, r.group_style, r.cost}].push_back(r.rating);
  }
  for (const RankRow& r : rows.ranks) {
    p2.insert(r.participant);
    if (r.motion_cost == "ssd")
      sc[{r.participant, r.ranked_style, "ssd"}].push_back(r.score);
    else if (r.motion_style == r.ranked_style)
      sc[{r.participant, r.ranked_style, r.motion_cost}].push_back(r.score);
  }
  const std::vector<int> participants1 = Sorted(p1), participants2 = Sorted(p2);
  json tests = json::array();
  LearnedVsSsd(per, participants1, styles, learned, 1, "style rating", &tests);
  ForcedChoice(rows, styles, learned, &tests);
  LearnedVsSsd(sc, participants2, styles, learned, 2, "ranking score", &tests);
  PooledStyleRating(per, participants1, styles, learned, &tests);
  std::vector<double> p;
  for (const auto& t : tests) p.push_back(t["p"].get<double>());
  const std::vector<double> adj = Holm(p);
  for (size_t i = 0; i < tests.size(); ++i) {
    tests[i]["p_holm"] = adj[i];
    tests[i]["significant_0.05"] = adj[i] < 0.05;
  }
  return {{"alpha", 0.05},
          {"correction", "Holm over all " + std::to_string(tests.size()) + " tests"},
          {"tests", tests},
          {"study1_participants", participants1.size()},
          {"study2_participants", participants2.size()}};
}

namespace {

// A CSV with a header and plain fields (no quoting: the runner's and the export's names are
// identifiers). Returns rows as header -> value.
std::vector<std::map<std::string, std::string>> ReadCsv(const std::string& path,
                                                        const std::vector<std::string>& need) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read");
  std::string line;
  std::vector<std::string> header;
  auto split = [](const std::string& s) {
    std::vector<std::string> f;
    std::stringstream ss(s);
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    if (!s.empty() && s.back() == ',') f.push_back("");
    return f;
  };
  if (!std::getline(in, line)) throw InputError(path + ":1: expected a header line");
  header = split(line);
  for (const auto& n : need)
    if (std::find(header.begin(), header.end(), n) == header.end())
      throw InputError(path + ":1: expected a column '" + n + "'");
  std::vector<std::map<std::string, std::string>> rows;
  for (int ln = 2; std::getline(in, line); ++ln) {
    if (line.empty()) continue;
    const auto f = split(line);
    if (f.size() != header.size())
      throw InputError(path + ":" + std::to_string(ln) + ": expected " +
                       std::to_string(header.size()) + " fields, got " + std::to_string(f.size()));
    std::map<std::string, std::string> r;
    for (size_t i = 0; i < f.size(); ++i) r[header[i]] = f[i];
    r["#line"] = std::to_string(ln);
    rows.push_back(r);
  }
  return rows;
}

int Int(const std::map<std::string, std::string>& r, const std::string& k,
        const std::string& path) {
  try {
    size_t used = 0;
    const int v = std::stoi(r.at(k), &used);
    if (used == r.at(k).size()) return v;
  } catch (const std::exception&) {
  }
  throw InputError(path + ":" + r.at("#line") + ": " + k + ": expected an integer, got '" +
                   r.at(k) + "'");
}

}  // namespace

StudyRows ReadStudyRows(const std::string& dir) {
  StudyRows out;
  const std::string f1 = dir + "/study1_ratings.csv", f2 = dir + "/study1_choices.csv",
                    f3 = dir + "/study2_ranks.csv";
  for (const auto& r : ReadCsv(f1, {"participant", "task", "instance", "group_style", "cost",
                                    "motion_style", "rated_style", "rating"}))
    out.ratings.push_back({Int(r, "participant", f1), r.at("task"), r.at("instance"),
                           r.at("group_style"), r.at("cost"), r.at("motion_style"),
                           r.at("rated_style"), Int(r, "rating", f1)});
  for (const auto& r : ReadCsv(f2, {"participant", "task", "instance", "style", "chosen_cost"}))
    out.choices.push_back({Int(r, "participant", f2), r.at("task"), r.at("instance"), r.at("style"),
                           r.at("chosen_cost")});
  for (const auto& r : ReadCsv(f3, {"participant", "task", "instance", "set_cost", "ranked_style",
                                    "motion_cost", "motion_style", "position", "score"}))
    out.ranks.push_back({Int(r, "participant", f3), r.at("task"), r.at("instance"),
                         r.at("set_cost"), r.at("ranked_style"), r.at("motion_cost"),
                         r.at("motion_style"), Int(r, "position", f3), Int(r, "score", f3)});
  return out;
}

}  // namespace stylecost
