// The learning loop of Section II-D: optimize under the current cost, make exploration queries,
// execute them in MuJoCo, ask the rater, update; until the label budget is spent.
#pragma once

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/optimizer.h"
#include "learn/preferences.h"
#include "learn/queries.h"
#include "learn/raters.h"
#include "learn/style_cost.h"

namespace stylecost {

struct TrainOptions {
  std::string style = "sad";
  std::string kind = "featurized";    // or "neural"
  std::vector<std::string> features;  // featurized; empty: DefaultFeatures(style)
  int labels = 16;                    // budget (paper: 16 happy, 16 sad, 15 hesitant)
  int batch = 4;                      // queries per batch; weights update after each batch
  double lambda = 1.0;                // C_style + lambda C_ssd
  int T = 10;
  double duration = 3.0;                                         // s
  std::vector<std::string> tasks{"carry", "place", "handover"};  // their train instances
  double l2 = 1e-4;                                              // featurized: L2 on w
  NeuralTrainOptions nn;
  QueryOptions queries;
  PlannerOptions planner;
  uint64_t seed = 1;
  std::string label_log;  // JSON lines, one per answer, flushed and synced as it arrives
};

struct BatchLog {
  int batch = 0, labels = 0;
  std::string task, instance;
  std::string plan_status;
  double plan_ms = 0, execute_ms = 0, rate_ms = 0;
  FitReport fit;
};

struct TrainResult {
  StyleCost cost;
  std::vector<LabeledPair> pairs;
  std::vector<BatchLog> batches;
  double seconds = 0;
};

// Throws InputError for bad options; RaterError (after the labels so far are in the log) when
// the rater fails.
TrainResult TrainStyleCost(const TrainOptions& o, Rater* rater,
                           const std::function<void(const BatchLog&)>& progress = nullptr);

// Refits a cost of the options' kind on some pairs (used by the loop and by tests).
StyleCost FitStyleCost(const TrainOptions& o, std::shared_ptr<const RobotModel> robot,
                       const std::vector<LabeledPair>& pairs, FitReport* report);

// C_style + lambda C_ssd as the planner's cost.
WeightedSumCost PlanningCost(const StyleCost* style, double lambda);

}  // namespace stylecost
