// Experiment files (experiments/*.yaml) and the runner behind `stylecost run`: the paper's whole
// pipeline. For each style and learned cost type, the learning loop of Section II-D; then, on
// every held-out start/goal, planning with each learned cost and SSD, execution in MuJoCo,
// videos; then the two studies with simulated participants, the held-out preference accuracy
// and learning curves; then plots and a report. The file format is in experiments/README.md.
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/optimizer.h"
#include "learn/label_server.h"
#include "learn/preferences.h"
#include "learn/queries.h"
#include "learn/raters.h"

namespace stylecost {

struct RaterConfig {
  std::string kind = "simulated";  // simulated | external | human (the labeling page)
  double beta = 5;                 // simulated: rationality, per unit of score
  double lapse = 0.05;             // simulated: probability of a random answer
  double tie_band = 0;             // simulated: |score difference| below this is a tie
  std::string command;             // external: run through /bin/sh
  double timeout_s = 30;           // external: per answer; human: per batch (0: none)
};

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

struct RunOptions {
  std::string out;     // overrides the file's output directory
  int jobs = -1;       // overrides the file's jobs (-1: keep)
  std::string video;   // overrides the file's video mode
  bool fresh = false;  // delete an earlier run in the output directory instead of resuming it
  bool quiet = false;  // no progress lines
  // People in the loop: every style's rater becomes the labeling page (stylecost label).
  bool human_all = false;
  // The labeling page's server, started when a style's rater is human (run_dir is set by the
  // run). Its URL is printed; on_serving (if set) gets it too.
  ServerOptions server;
  double undo_window_s = 1.0;  // a complete batch waits this long for an undo, s
  std::function<void(const std::string& url)> on_serving;
};

struct RunSummary {
  std::string out_dir;
  double seconds = 0;
  int labels_asked = 0, labels_replayed = 0;
  int plans = 0, plans_failed = 0;
  std::vector<std::string> warnings;
};

// Runs the experiment; resumes an earlier, interrupted run of the same configuration in the
// output directory. Throws InputError for bad input and RaterError when a rater fails (every
// answer given before is in the run's label logs).
RunSummary RunExperiment(const ExperimentConfig& c, const RunOptions& o);

// Runs tools/report.py (Debian's python3) on a run directory: plots, stats.json, report.html,
// with the human study results when RUN_DIR/human/ holds them. Returns the files it wrote, or
// nullopt (output holds what it printed) when it failed.
std::optional<std::vector<std::string>> RunReportScript(const std::string& dir, bool plots,
                                                        bool report, std::string* output);
// Adds files (relative) to the run's manifest.json.
void AddToManifest(const std::string& dir, const std::vector<std::string>& files);

}  // namespace stylecost
