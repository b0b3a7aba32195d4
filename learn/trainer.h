// The learning loop of Section II-D: optimize under the current cost, make exploration queries,
// execute them in MuJoCo, ask the rater, refit; until the label budget is spent. What it trains
// is a TrainConfig (learn/train_config.h); the batch's queries come from learn/query_pool.h, the
// answers from the rater or the label log (learn/label_log.h).
#pragma once

#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "learn/label_log.h"
#include "learn/query_pool.h"
#include "learn/raters.h"
#include "learn/style_cost.h"
#include "learn/train_config.h"
#include "learn/training_scenes.h"

namespace stylecost {

struct TrainOptions {
  TrainConfig config;
  std::string label_log;  // JSON lines, one per answer, flushed and synced as it arrives
  // Answers already given (from a label log, by query id): such a query is not asked again;
  // its logged motions must equal the regenerated ones (else InputError: the setup changed).
  std::map<int, nlohmann::json> replay;
  // Called after each update with the current cost; its value is the batch's heldout_accuracy.
  std::function<double(const StyleCost&)> evaluate;
};

struct TrainResult {
  StyleCost cost;
  std::vector<LabeledPair> pairs;
  std::vector<BatchLog> batches;
  double seconds = 0;
};

// Throws InputError for bad options ("key: what", keys of TrainConfig); RaterError (after the
// labels so far are in the log) when the rater fails.
TrainResult TrainStyleCost(const TrainOptions& o, const std::vector<TrainingScene>& scenes,
                           Rater* rater,
                           const std::function<void(const BatchLog&)>& progress = nullptr);

// Refits a cost of the configuration's kind on some pairs (used by the loop and by tests);
// `seed` drives the posterior sampler (featurized) or the bootstrap (neural, whose networks
// take o.model_seed).
StyleCost FitStyleCost(const TrainConfig& o, std::shared_ptr<const RobotModel> robot,
                       const std::vector<LabeledPair>& pairs, FitReport* report, uint64_t seed = 1);

}  // namespace stylecost
