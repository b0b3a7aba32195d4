// The learning loop of Section II-D: optimize under the current cost, make exploration queries,
// execute them in MuJoCo, ask the rater, update; until the label budget is spent.
#pragma once

#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/planning/optimizer.h"
#include "learn/posterior.h"
#include "learn/preferences.h"
#include "learn/queries.h"
#include "learn/raters.h"
#include "learn/style_cost.h"
#include "tasks/task.h"

namespace stylecost {

// One task's scene, loaded once by the caller (the runner's scenes, or LoadTrainingScenes for
// the CLI): its model, a planner on it and the instances to train on.
struct TrainingScene {
  std::string task;    // the task's name (file stem)
  std::string source;  // what the caller named it by (a shipped name or a task-file path)
  std::shared_ptr<const MujocoModel> model;
  std::shared_ptr<Planner> planner;
  std::vector<Instance> train;
};

// Where a bad option came from, for the error message: a CLI flag or an experiment-file field.
struct TrainFields {
  std::string labels = "--labels", batch = "--batch", T = "--T", features = "--features",
              tasks = "--tasks", candidates = "--candidates", ensemble = "--ensemble";
};

struct TrainOptions {
  std::string style = "sad";
  CostKind kind = CostKind::kFeaturized;
  std::vector<std::string> features;  // featurized; empty: DefaultFeatures(style)
  int labels = 16;                    // budget (paper: 16 happy, 16 sad, 15 hesitant)
  int batch = 4;                      // queries per batch; weights update after each batch
  double lambda = 1.0;                // C_style + lambda C_ssd
  int T = 10;
  double duration = 3.0;       // s
  PosteriorOptions posterior;  // featurized: the prior and the sampler
  bool map_estimate = false;   // featurized: plan with the MAP (else the posterior mean direction)
  NeuralTrainOptions nn;
  int ensemble = 1;  // neural: networks trained per update (different seeds, bootstrap resamples)
  QueryOptions queries;
  uint64_t seed = 1;
  std::string label_log;  // JSON lines, one per answer, flushed and synced as it arrives
  // Answers already given (from a label log, by query id): such a query is not asked again;
  // its logged motions must equal the regenerated ones (else InputError: the setup changed).
  std::map<int, nlohmann::json> replay;
  // Called after each update with the current cost; its value is the batch's heldout_accuracy.
  std::function<double(const StyleCost&)> evaluate;
  TrainFields fields;
};

// Loads task files (shipped names or paths) and resolves their instances (IK seeded by seed);
// train_instances (by task name) picks instances, else each file's train split. Throws
// InputError naming `field` for an unknown task or instance.
std::vector<TrainingScene> LoadTrainingScenes(
    const std::vector<std::string>& tasks,
    const std::map<std::string, std::vector<std::string>>& train_instances,
    const PlannerOptions& planner, uint64_t seed, const std::string& field = "--tasks");

// Reads a label log written by TrainStyleCost: its complete lines by query id. A last line
// cut short by a crash (no newline, or not JSON) was never committed: it is cut off the file.
// Throws InputError naming the file and line of a bad line elsewhere.
std::map<int, nlohmann::json> ReadLabelLog(const std::string& path);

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

struct TrainResult {
  StyleCost cost;
  std::vector<LabeledPair> pairs;
  std::vector<BatchLog> batches;
  double seconds = 0;
};

// Throws InputError for bad options; RaterError (after the labels so far are in the log) when
// the rater fails.
TrainResult TrainStyleCost(const TrainOptions& o, const std::vector<TrainingScene>& scenes,
                           Rater* rater,
                           const std::function<void(const BatchLog&)>& progress = nullptr);

// Refits a cost of the options' kind on some pairs (used by the loop and by tests); `seed`
// drives the posterior sampler (featurized) or the networks (neural, with o.nn.seed).
StyleCost FitStyleCost(const TrainOptions& o, std::shared_ptr<const RobotModel> robot,
                       const std::vector<LabeledPair>& pairs, FitReport* report, uint64_t seed = 1);

// The Bradley-Terry cost of each motion under each member of a learned cost (posterior samples
// of the weights, or the ensemble's networks before their output scaling): motions x members,
// so that P(A preferred | member s) = sigma(C(B, s) - C(A, s)).
Eigen::MatrixXd MemberCosts(const StyleCost& c, const std::vector<WaypointStates>& motions);

// The query strategy of the cost the options train: queries.strategy (featurized) or
// queries.neural_strategy (neural).
QueryStrategy Strategy(const TrainOptions& o);

// C_style + lambda C_ssd as the planner's cost.
WeightedSumCost PlanningCost(const StyleCost* style, double lambda);

}  // namespace stylecost
