#include "learn/query_pool.h"

#include <chrono>
#include <map>

#include "core/error.h"
#include "core/fnv.h"
#include "learn/queries.h"
#include "learn/style_cost.h"

namespace stylecost {
namespace {

double Ms(std::chrono::steady_clock::time_point t0) {
  return 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Plans x0 on the item under the current cost (SSD alone if that fails), draws `want`
// variations of it and executes them all; appends x0 and then the variations to `pool`. A plan
// pressed against an obstacle may have no collision-free variation: then SSD's plan is varied
// instead; false (nothing appended) when that has none either.
bool AddInstanceMotions(const TrainConfig& o, const TrainItem& it, const StyleCost* current,
                        int want, std::mt19937_64* rng, BatchLog* bl, std::vector<PoolMotion>* pool,
                        bool active) {
  const TrainingScene& sc = *it.scene;
  const Instance& inst = *it.inst;
  const std::string name = sc.task + "/" + inst.name;
  Trajectory x0;
  auto t0 = std::chrono::steady_clock::now();
  SolveResult r = sc.planner->Plan(PlanningCost(current, o.lambda), inst.start, inst.goal, o.T,
                                   o.duration, name, &x0);
  std::string status = ToString(r.status);
  bool ssd = !current;
  auto plan_ssd = [&] {
    r = sc.planner->Plan(PlanningCost(nullptr, o.lambda), inst.start, inst.goal, o.T, o.duration,
                         name, &x0);
    ssd = true;
    if (!r.ok()) throw InputError(name + ": cannot plan: " + r.message);
  };
  if (!r.ok()) {
    plan_ssd();
    status += " (fell back to SSD: " + std::string(ToString(r.status)) + ")";
  }
  std::vector<Eigen::MatrixXd> vars =
      Variations(x0.waypoints, want, sc.planner.get(), o.queries, rng, nullptr, active);
  if (vars.empty() && !ssd) {
    plan_ssd();
    status += " (no collision-free variation: varied SSD's plan)";
    vars = Variations(x0.waypoints, want, sc.planner.get(), o.queries, rng, nullptr, active);
  }
  if (vars.empty()) status += " (no collision-free variation: skipped)";
  bl->plan_status += (bl->plan_status.empty() ? "" : ", ") + status;
  bl->plan_ms += Ms(t0);
  if (vars.empty()) return false;
  t0 = std::chrono::steady_clock::now();
  pool->push_back({&it, x0.waypoints, Execute(*sc.model, x0)});
  for (const auto& v : vars)
    pool->push_back({&it, v, Execute(*sc.model, Trajectory{v, o.duration})});
  bl->execute_ms += Ms(t0);
  return true;
}

[[noreturn]] void NoVariation(const BatchInput& in, bool active) {
  throw InputError("no collision-free variation found on any of the " +
                   std::to_string(in.items.size()) + " training instances; lower queries." +
                   (active ? "pool_norm" : "norm") +
                   " (the perturbation size, rad) or queries.clearance (m)");
}

// The paper's batch: x0 of the batch's instance and its variations, paired by QueryPairs.
BatchPlan PaperBatch(const BatchInput& in, std::mt19937_64* rng, BatchLog* bl) {
  BatchPlan p;
  // The batch's instance, or the next one that has variations.
  size_t k = 0;
  while (!AddInstanceMotions(in.config, in.items[(in.batch + k) % in.items.size()], in.current,
                             in.want, rng, bl, &p.pool, false))
    if (++k == in.items.size()) NoVariation(in, false);
  p.pairs = QueryPairs(static_cast<int>(p.pool.size()) - 1);
  return p;
}

// The members the pool is scored by (nullptr: none yet).
std::shared_ptr<const LearnedModel> Members(const BatchInput& in, const QueryStrategy& s) {
  const TrainConfig& o = in.config;
  const LearnedCostKind& kind = o.Kind();
  if (!in.current) return kind.PriorMembers(o, in.robot, Fnv1a(o.seed, "prior"));
  if (s.committee()) {
    const FitInput fit{o, in.robot, in.labelled,
                       Fnv1a(o.seed, "committee/" + std::to_string(in.batch))};
    return kind.Committee(fit, *in.current);
  }
  return in.current->model;
}

BatchPlan ActiveBatch(const BatchInput& in, const QueryStrategy& s, std::mt19937_64* rng,
                      BatchLog* bl) {
  const TrainConfig& o = in.config;
  BatchPlan p;
  const int ni = std::min<int>(o.queries.instances, static_cast<int>(in.items.size()));
  const int per = o.queries.candidates / ni;
  std::vector<std::pair<int, int>> ranges;  // each instance's [begin, end) in the pool
  // ni instances from the batch's on; one without variations gives its place to the next.
  for (size_t k = 0; static_cast<int>(ranges.size()) < ni && k < in.items.size(); ++k) {
    const int begin = static_cast<int>(p.pool.size());
    if (AddInstanceMotions(o, in.items[(in.batch + k) % in.items.size()], in.current, per - 1, rng,
                           bl, &p.pool, true))
      ranges.push_back({begin, static_cast<int>(p.pool.size())});
  }
  if (ranges.empty()) NoVariation(in, true);
  bl->candidates = static_cast<int>(p.pool.size());
  const auto t0 = std::chrono::steady_clock::now();
  const std::shared_ptr<const LearnedModel> members = Members(in, s);
  if (!members) {  // no labels and no prior members: the paper's pairs of the first instance
    for (const auto& [a, b] : QueryPairs(ranges[0].second - ranges[0].first - 1))
      if (static_cast<int>(p.pairs.size()) < in.want) p.pairs.push_back({a, b});
    bl->select_ms = Ms(t0);
    return p;
  }
  std::vector<WaypointStates> states;
  for (const PoolMotion& m : p.pool)
    states.push_back(TrackedStates(m.tracked, in.robot->base_position));
  const Eigen::MatrixXd C = members->MemberCosts(states);
  std::vector<std::pair<int, int>> cand;
  for (const auto& [begin, end] : ranges)
    for (int i = begin; i < end; ++i)
      for (int j = i + 1; j < end; ++j) cand.push_back({i, j});
  Eigen::MatrixXd P(cand.size(), C.cols());
  const double lapse = o.Kind().Lapse(o);  // what an answer tells about the members
  for (size_t r = 0; r < cand.size(); ++r)
    for (int m = 0; m < C.cols(); ++m) {
      const double u = C(cand[r].second, m) - C(cand[r].first, m);
      const double q = u >= 0 ? 1 / (1 + std::exp(-u)) : std::exp(u) / (1 + std::exp(u));
      P(r, m) = lapse / 2 + (1 - lapse) * q;
    }
  std::vector<double> gains;
  for (int r : s.Select(P, in.want, &gains)) p.pairs.push_back(cand.at(r));
  if (!gains.empty()) {
    double info = 0;
    for (double g : gains) info += g;
    bl->information = info;
  }
  bl->select_ms = Ms(t0);
  return p;
}

}  // namespace

WeightedSumCost PlanningCost(const StyleCost* style, double lambda) {
  WeightedSumCost c;
  if (style) c.AddCost("style", style->cost(), 1.0);
  c.AddCost("ssd", std::make_shared<SsdCost>(), lambda, /*base=*/true);
  return c;
}

WeightedSumCost BlendedCost(const std::vector<std::pair<const StyleCost*, double>>& styles,
                            double lambda, std::vector<std::string>* terms) {
  if (styles.empty()) return PlanningCost(nullptr, 1.0);
  WeightedSumCost c;
  std::map<std::string, int> seen;
  for (const auto& [style, weight] : styles) {
    std::string term = "style";
    if (styles.size() > 1) {
      term = style->style.empty() || style->style == "ssd" ? "style" : style->style;
      if (const int k = ++seen[term]; k > 1) term += "_" + std::to_string(k);
    }
    c.AddCost(term, style->cost(), weight);
    if (terms) terms->push_back(term);
  }
  c.AddCost("ssd", std::make_shared<SsdCost>(), lambda, /*base=*/true);
  return c;
}

BatchPlan MakeBatch(const BatchInput& in, std::mt19937_64* rng, BatchLog* log) {
  const QueryStrategy& s = in.config.Strategy();
  return s.needs_pool() ? ActiveBatch(in, s, rng, log) : PaperBatch(in, rng, log);
}

}  // namespace stylecost
