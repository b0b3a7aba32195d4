// Experiment files (experiments/*.yaml): the configuration structs and their loader, the bottom
// of the runner. Each struct lists its fields once, in Visit (core/config_rule.h), for reading
// (learn/runner/config_io.h), checking and writing. The file format is in experiments/README.md.
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/planning/optimizer.h"
#include "learn/people/online_study.h"
#include "learn/posterior.h"
#include "learn/preferences.h"
#include "learn/queries.h"
#include "learn/raters.h"
#include "learn/style_cost.h"
#include "learn/train_config.h"
#include "tasks/yaml_util.h"

namespace stylecost {

enum class VideoMode { kOff, kFast, kStudy };  // stimulus videos of the evaluated motions
const char* ToString(VideoMode m);             // "off", "fast", "study"
std::optional<VideoMode> VideoModeFromString(const std::string& s);
inline std::vector<VideoMode> EnumValues(VideoMode) {
  return {VideoMode::kOff, VideoMode::kFast, VideoMode::kStudy};
}

struct StyleConfig {
  std::string name;
  int labels = 16;
  std::vector<std::string> features;  // featurized cost; default DefaultFeatures(name)
  RaterConfig rater;
  TraitWeights traits;  // what a simulated rater or participant sees (built-in for the paper's)
  // false: a style only people or an external program judge (no built-in rater, no traits given):
  // it learns and plans, with no held-out accuracy and no simulated studies (the human studies,
  // stylecost study, evaluate it).
  bool has_traits = true;
  std::string where;  // "file:line"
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
  // The crowd's careless participants (issue 28): this fraction answers everything at random
  // (ratings, choices, rankings and the catch trials of online.catch_trials); participants who
  // fail online.exclude_after_failed checks are excluded from the analysis, as people are.
  double random_fraction = 0;
  // And this fraction answers the pages attentively but misses the checks' instructions (each
  // catch trial failed with 1/2): the cost of the exclusion rule, attentive people excluded.
  double check_fail_fraction = 0;
  template <class V>
  void Visit(V& v);  // beta: [min, max]
};

struct EvaluationConfig {
  int heldout_pairs = 40;  // per style: labelled pairs on held-out instances
  int study1_participants = 60, study2_participants = 30;
  ParticipantConfig participants;
  template <class V>
  void Visit(V& v) {
    v("heldout_pairs", heldout_pairs, Rule::AtLeast(0));
    v("study1_participants", study1_participants, Rule::AtLeast(1));
    v("study2_participants", study2_participants, Rule::AtLeast(1));
    v.Map("participants", participants);
  }
};

struct OutputConfig {
  std::string dir;  // default out/runs/NAME
  bool trajectories = true, tracked = true, plots = true, report = true;
  template <class V>
  void Visit(V& v) {
    v("dir", dir);
    v("trajectories", trajectories);
    v("tracked", tracked);
    v("plots", plots);
    v("report", report);
  }
};

struct ExperimentConfig {
  std::string file, name;
  uint64_t seed = 1;
  std::string robot = "jaco7";
  std::vector<TaskConfig> tasks;
  std::vector<StyleConfig> styles;
  std::vector<std::string> costs{"featurized", "neural", "ssd"};  // as listed; ssd required
  // What the learning jobs share: batch, lambda, T, duration, queries, neural, ensemble,
  // featurized at the file's top level; each job overlays its style's labels and features, its
  // kind, strategy and seed (TrainConfigFor).
  TrainConfig train;
  // The query strategy of each cost kind (queries.strategy for featurized,
  // queries.neural_strategy, queries.KIND_strategy for others; default: the kind's own).
  std::map<std::string, std::string> strategies;
  PlannerOptions planner;
  RaterConfig rater;  // every style's, unless its own rater overrides keys
  VideoMode video = VideoMode::kOff;
  EvaluationConfig evaluation;
  OutputConfig output;
  OnlineStudyConfig online;  // the study pages for crowd participants (not in the fingerprint)
  int jobs = 0;              // parallel learning jobs; 0: one per core

  std::vector<std::string> LearnedCosts() const;  // costs without "ssd", as listed
  // "" when the simulated studies can run, else why not (the styles without traits).
  std::string SimulatedStudiesOff() const;
  std::string StrategyOf(const std::string& kind) const;
};

// The learning job's configuration: the shared one with the style's labels and features, the
// kind, its strategy and the job's seeds (derived from the experiment's seed and the job).
TrainConfig TrainConfigFor(const ExperimentConfig& c, size_t style, const std::string& kind);

// Parses and validates everything before any work: unknown keys, wrong types, impossible
// values, a held-out instance also used for training, a style without a rater, unknown tasks,
// instances and features. Throws InputError "file:line: key: what was expected".
ExperimentConfig LoadExperiment(const std::string& path);
// The same for a parsed document (relative task paths are relative to r.path()).
ExperimentConfig LoadExperiment(const YamlReader& r);

// The resolved configuration (every default filled in, task files as paths), as the manifest
// records it: itself a valid experiment file (JSON is YAML) with the same fingerprint.
nlohmann::json ToJson(const ExperimentConfig& c);

// FNV-1a of neural.pretrained's file (16 hex digits), "" without one: the manifest records it.
std::string PretrainedBodyHash(const ExperimentConfig& c);

// The configuration that decides the results (ToJson without jobs, video and output
// directory; the pretrained body's hash): what a resumed run must share with the first.
std::string Fingerprint(const ExperimentConfig& c);

}  // namespace stylecost
