#include "learn/runner/heldout_pool.h"

#include <chrono>
#include <random>

#include "core/error.h"
#include "core/fnv.h"
#include "learn/queries.h"
#include "learn/runner/run_dir.h"

namespace stylecost {

HeldOutPool BuildHeldOutPool(const ExperimentConfig& c, const RunScenes& scenes) {
  const auto t = std::chrono::steady_clock::now();
  HeldOutPool out;
  int n_inst = 0;
  for (const RunScene& s : scenes.scenes) n_inst += s.held_out.size();
  const int per =
      c.evaluation.heldout_pairs > 0 ? (c.evaluation.heldout_pairs + n_inst - 1) / n_inst : 0;
  // Each pool motion's traits and states once; pairs index them.
  std::vector<MotionTraits> traits;
  std::vector<WaypointStates> states;
  std::vector<std::pair<size_t, size_t>> pool;
  for (const RunScene& s : scenes.scenes) {
    for (const Instance& inst : s.held_out) {
      Motion m;
      m.task = s.task.name;
      m.instance = inst.name;
      m.cost = "ssd";
      m.result = s.planner->Plan(PlanningCost(nullptr, c.train.lambda), inst.start, inst.goal,
                                 c.train.T, c.train.duration, m.task + "/" + m.instance, &m.traj);
      m.planned_ok = m.result.ok();
      if (!m.planned_ok)
        throw InputError(m.task + "/" + m.instance +
                         ": the SSD baseline cannot be planned: " + m.result.message);
      m.tracked = Execute(*s.model, m.traj);
      m.traits = Traits(m.tracked);
      out.ssd.push_back(m);
      if (per == 0) continue;
      std::mt19937_64 rng(Fnv1a(c.seed, "heldout/" + m.task + "/" + m.instance));
      const auto vars =
          Variations(m.traj.waypoints, per + 1, s.planner.get(), c.train.queries, &rng);
      const size_t first = traits.size();
      auto add = [&](const TrackedMotion& tm) {
        traits.push_back(Traits(tm));
        states.push_back(TrackedStates(tm, scenes.robot->base_position));
      };
      add(m.tracked);
      for (const auto& v : vars) add(Execute(*s.model, Trajectory{v, c.train.duration}));
      const auto pairs = QueryPairs(static_cast<int>(vars.size()));
      for (size_t k = 0; k < pairs.size() && static_cast<int>(k) < per; ++k)
        pool.push_back({first + pairs[k].first, first + pairs[k].second});
    }
  }
  out.pairs.assign(c.styles.size(), {});
  for (size_t st = 0; st < c.styles.size(); ++st) {
    if (!c.styles[st].has_traits) continue;  // nobody to label them noise-free
    for (const auto& [a, b] : pool) {
      const double sa = StyleScoreOf(c, st, traits[a]), sb = StyleScoreOf(c, st, traits[b]);
      if (std::abs(sa - sb) < 1e-9) continue;
      LabeledPair p;
      p.a = states[a];
      p.b = states[b];
      p.choice = sa < sb ? Choice::kA : Choice::kB;
      out.pairs[st].push_back(p);
    }
  }
  out.pool_pairs = pool.size();
  out.seconds = Since(t);
  return out;
}

}  // namespace stylecost
