#include "tools/bench/bench_pools.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "learn/queries.h"
#include "learn/query_pool.h"
#include "learn/raters.h"
#include "learn/style_cost.h"

namespace stylecost {

std::vector<WaypointStates> PaperPoolStates(const std::vector<TrainingScene>& scenes, int vars,
                                            uint64_t seed, std::vector<std::pair<int, int>>* pairs,
                                            std::vector<TrackedMotion>* tracked) {
  std::mt19937_64 rng(seed);
  std::vector<WaypointStates> states;
  for (const TrainingScene& sc : scenes) {
    const Eigen::Vector3d base = sc.model->world().robot.base_position;
    for (const Instance& inst : sc.train) {
      Trajectory x0;
      const SolveResult r = sc.planner->Plan(PlanningCost(nullptr, 1), inst.start, inst.goal, 10,
                                             3.0, inst.name, &x0);
      if (!r.ok()) continue;
      const int first = static_cast<int>(states.size());
      std::vector<Eigen::MatrixXd> m{x0.waypoints};
      for (auto& v : Variations(x0.waypoints, vars, sc.planner.get(), QueryOptions{}, &rng))
        m.push_back(v);
      for (const auto& w : m) {
        TrackedMotion t = Execute(*sc.model, Trajectory{w, 3.0});
        states.push_back(TrackedStates(t, base));
        if (tracked) tracked->push_back(std::move(t));
      }
      for (const auto& [i, j] : QueryPairs(static_cast<int>(m.size()) - 1))
        pairs->push_back({first + i, first + j});
    }
  }
  return states;
}

LabelPool TrainingLabelPool(int labels, uint64_t seed) {
  const auto scenes = LoadTrainingScenes({"carry", "place", "handover"}, {}, PlannerOptions{});
  size_t instances = 0;
  for (const TrainingScene& sc : scenes) instances += sc.train.size();
  const int vars = std::max<int>(1, std::ceil(labels / std::max<double>(1, instances)));
  LabelPool pool;
  pool.states = PaperPoolStates(scenes, vars, seed ^ 0x9e7aULL, &pool.pairs, &pool.tracked);
  if (static_cast<int>(pool.pairs.size()) > labels) pool.pairs.resize(labels);
  return pool;
}

std::vector<std::pair<std::string, std::vector<LabeledPair>>> SimulatedStyleLabels(
    const LabelPool& pool, const std::vector<std::string>& styles, uint64_t seed) {
  std::vector<std::pair<std::string, std::vector<LabeledPair>>> out;
  for (const std::string& style : styles) {
    const SimulatedRater rater(style, 5, 0.05, seed);
    std::mt19937_64 rng(seed ^ std::hash<std::string>()(style));
    std::uniform_real_distribution<double> u(0, 1);
    std::vector<LabeledPair> ps;
    for (const auto& [i, j] : pool.pairs) {
      const bool a = u(rng) < rater.ProbabilityA(pool.tracked[i], pool.tracked[j]);
      ps.push_back({pool.states[i], pool.states[j], a ? Choice::kA : Choice::kB});
    }
    out.push_back({style, std::move(ps)});
  }
  return out;
}

}  // namespace stylecost
