// The learning jobs of a run: one per (style, learned cost type), each the learning loop of
// Section II-D (learn/trainer.h) in its own process, resumed from its label log. A finished job
// leaves costs/KEY.cost.json, learning/KEY.json (the learning curve) and learning/KEY.timing.json.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "learn/runner/experiment.h"
#include "learn/runner/heldout_pool.h"
#include "learn/runner/run_dir.h"
#include "learn/runner/scenes.h"
#include "learn/runner/server_process.h"
#include "learn/style_cost.h"

namespace stylecost {

struct LearnedCosts {
  std::map<std::string, StyleCost> costs;            // by job key, "sad_featurized"
  std::map<std::string, nlohmann::json> results;     // learning/KEY.json
  nlohmann::json timing = nlohmann::json::object();  // per job, and the run's learning_s, jobs
  int labels_asked = 0, labels_replayed = 0;         // by this invocation's jobs
  std::string label_url;                             // when the labeling page served
};

// Runs the jobs not finished in run (o.jobs or c.jobs at once), then loads every job's result.
// When a style's rater is a person, starts the labeling page's server (the caller owns it and
// stops it when the run ends).
LearnedCosts LearnStyleCosts(const ExperimentConfig& c, const RunOptions& o,
                             const RunScenes& scenes, const HeldOutPool& pool, RunDir* run,
                             const Progress& progress, ServerProcess* server);

}  // namespace stylecost
