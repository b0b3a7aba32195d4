// Experiment files (experiments/*.yaml): the configuration structs and their loader, the bottom
// of the runner. The file format is in experiments/README.md.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/optimizer.h"
#include "learn/preferences.h"
#include "learn/queries.h"
#include "learn/raters.h"

namespace stylecost {

struct StyleConfig {
  std::string name;
  int labels = 16;
  std::vector<std::string> features;  // featurized cost; default DefaultFeatures(name)
  RaterConfig rater;
  TraitWeights traits;  // what a simulated rater or participant sees (built-in for the paper's)
  std::string where;    // "file:line"
};

struct TaskConfig {
  std::string task;                          // shipped name ("carry") or a path to a task file
  std::string name;                          // the task file's stem
  std::vector<std::string> train, held_out;  // instance names; empty: the file's own split
  bool train_given = false, held_out_given = false;
  std::string where;
};

// Simulated study participants (learn/runner/simulated_study.h).
struct ParticipantConfig {
  double beta_min = 1, beta_max = 8;  // rationality, log-uniform, per standard deviation of score
  double lapse = 0.05;                // probability of a random answer
  double bias_sd = 0.5;               // per-participant offset on the 7-point scale
};

struct ExperimentConfig {
  std::string file, name;
  uint64_t seed = 1;
  std::string robot = "jaco7";
  std::vector<TaskConfig> tasks;
  std::vector<StyleConfig> styles;
  std::vector<std::string> costs{"featurized", "neural", "ssd"};
  int batch = 4;
  double lambda = 1;
  int T = 10;
  double duration = 3;  // s
  PlannerOptions planner;
  QueryOptions queries;
  NeuralTrainOptions neural;
  double featurized_l2 = 1e-4;
  std::string video = "off";  // off | fast | study
  int heldout_pairs = 40;     // per style: labelled pairs on held-out instances
  int study1_participants = 60, study2_participants = 30;
  ParticipantConfig participants;
  std::string out;  // output directory; default out/runs/NAME
  bool write_trajectories = true, write_tracked = true, plots = true, report = true;
  int jobs = 0;  // parallel learning jobs; 0: one per core

  std::vector<std::string> LearnedCosts() const;  // costs without "ssd"
};

// Parses and validates everything before any work: unknown keys, wrong types, impossible
// values, a held-out instance also used for training, a style without a rater, unknown tasks,
// instances and features. Throws InputError "file:line: key: what was expected".
ExperimentConfig LoadExperiment(const std::string& path);

// The resolved configuration (every default filled in), as the manifest records it.
nlohmann::json ToJson(const ExperimentConfig& c);

// The configuration that decides the results (ToJson without file, jobs, video and output
// directory): what a resumed run must share with the first.
std::string Fingerprint(const ExperimentConfig& c);

}  // namespace stylecost
