// A batch's queries: motions planned under the current cost, their variations executed in
// MuJoCo, and the pairs the strategy asks of them (learn/query_strategy.h). Used by the
// learning loop (learn/trainer.h).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "learn/cost_kind.h"
#include "learn/train_config.h"
#include "learn/training_scenes.h"
#include "sim/executor.h"

namespace stylecost {

// What happened in one batch (the loop's progress and the run's learning curve).
struct BatchLog {
  int batch = 0, labels = 0;
  std::string task, instance;  // the (first) instance of the batch's queries
  std::string plan_status;
  double plan_ms = 0, execute_ms = 0, rate_ms = 0;
  int candidates = 0;    // executed motions in the pool (active strategies)
  double select_ms = 0;  // choosing the batch from the pool (members' predictions, greedy)
  double information = std::nan("");  // joint information of the chosen queries, nats
  int asked = 0, replayed = 0;        // queries put to the rater, answers taken from the log
  double heldout_accuracy = std::nan("");
  FitReport fit;
};

// A training instance of a scene; batches take them in turn.
struct TrainItem {
  const TrainingScene* scene;
  const Instance* inst;
};

// One executed motion of a batch's pool.
struct PoolMotion {
  const TrainItem* item;
  Eigen::MatrixXd waypoints;  // D x T, rad
  TrackedMotion tracked;
};

struct BatchPlan {
  std::vector<PoolMotion> pool;
  std::vector<std::pair<int, int>> pairs;  // the queries: indices into pool
};

// What a batch is chosen from.
struct BatchInput {
  const TrainConfig& config;
  const std::vector<TrainItem>& items;
  int batch = 0;                             // 0-based; batch b starts at items[b % size]
  const StyleCost* current = nullptr;        // nullptr before the first labels: SSD alone
  const std::vector<LabeledPair>& labelled;  // the answers so far
  std::shared_ptr<const RobotModel> robot;
  int want = 0;  // queries to ask
};

// The paper's batch for a strategy without a pool; else a pool over queries.instances items
// (from the batch's own), every within-instance pair a candidate, `want` of them chosen by the
// strategy over the members (the current cost's, the kind's committee, or before the first
// labels the kind's prior members; a kind without those asks the paper's pairs of the first
// instance). Draws from rng.
BatchPlan MakeBatch(const BatchInput& in, std::mt19937_64* rng, BatchLog* log);

// C_style + lambda C_ssd as the planner's cost (SSD alone when style is null).
WeightedSumCost PlanningCost(const StyleCost* style, double lambda);

// A blend sum_i a_i C_i + lambda C_ssd (a_i >= 0; SSD alone when empty). One style keeps the term
// name "style" (as PlanningCost); several are named by their styles ("happy", "hesitant";
// "happy_2" for a second happy). `terms` receives the names.
WeightedSumCost BlendedCost(const std::vector<std::pair<const StyleCost*, double>>& styles,
                            double lambda, std::vector<std::string>* terms = nullptr);

}  // namespace stylecost
