// The evaluation on held-out instances: every learned cost (and SSD) planned on every held-out
// start/goal, executed in MuJoCo, written as trajectories, tracked motions and videos.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "learn/runner/heldout_pool.h"
#include "learn/runner/run_dir.h"
#include "learn/runner/scenes.h"
#include "learn/style_cost.h"

namespace stylecost {

struct Evaluation {
  std::vector<Motion> motions;  // per held-out instance: SSD, then each style x learned cost
  int plans = 0, plans_failed = 0;
  std::vector<std::string> warnings;  // a failed plan: the SSD motion stands in for it
  nlohmann::json timing = nlohmann::json::object();  // plans_ms, evaluation_s, render_s
};

// video: the run's mode, after the command line's override.
Evaluation EvaluateHeldOut(const ExperimentConfig& c, VideoMode video, const RunScenes& scenes,
                           const HeldOutPool& pool, const std::map<std::string, StyleCost>& costs,
                           RunDir* run, const Progress& progress);

}  // namespace stylecost
