// Subcommands of the stylecost program, callable from tests.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/planning/optimizer.h"
#include "learn/people/label_server.h"
#include "learn/runner/experiment.h"
#include "learn/trainer.h"
#include "sim/executor.h"
#include "sim/video.h"
#include "tools/cli/cli_flags.h"

namespace stylecost {

struct PlanArgs {
  std::string task = "carry";  // name or path of a task file
  std::string robot;           // a shipped robot or a robot file; empty: jaco7
  std::string instance;        // empty: all instances
  // "ssd", or learned cost files "FILE.json[:WEIGHT]": C = sum_i a_i C_i + lambda C_ssd
  std::vector<std::string> costs{"ssd"};
  double lambda = 1.0;
  int T = 0;            // 0: the task's
  double duration = 0;  // 0: the task's
  std::string out;      // a .json file (one instance) or a directory
  uint64_t seed = 1;
  PlannerOptions planner;
  bool quiet = false;
};
// Plans and writes trajectories; returns the number of failed instances.
int RunPlan(const PlanArgs& a);

// Plans every instance of every shipped task with SSD, executes each in MuJoCo, renders the
// held-out ones, and prints tables. Returns the number of failed plans and executions.
struct DemoArgs {
  std::string out = "out/demo";
  std::string robot;
  std::string video = "held_out";  // none, held_out, all
  PlannerOptions planner;
};
int RunDemo(const DemoArgs& a);

struct BenchArgs {
  std::vector<std::string> tasks{"carry", "place", "handover"};
  std::string robot;
  std::vector<int> T{10, 25};
  int count = 100;
  uint64_t seed = 1;
  std::string json;  // optional output file
  std::string cost = "ssd";
  double lambda = 1.0;
  int only = -1;  // >= 0: plan only this generated instance (0-based), to reproduce one
  PlannerOptions planner;
};
int RunBench(const BenchArgs& a);

struct SimulateArgs {
  std::string trajectory;  // a stylecost.trajectory file
  std::string out;         // a stylecost.tracked file (optional)
  std::string model;       // MJCF; default: the trajectory's "scene"
  std::string robot;       // default: the trajectory's "robot"
  TrackingOptions tracking;
};
// Executes a trajectory in MuJoCo, prints the tracking report, writes the tracked motion.
// Returns 0 when the motion tracked cleanly, 1 when it collided, saturated or warned.
int RunSimulate(const SimulateArgs& a);

struct RenderArgs {
  std::string trajectory, other;  // other: --side-by-side
  std::string out;                // .mp4, .webm or .png
  std::string model;
  std::string robot;  // default: the trajectory's "robot"
  std::string preset = "fast";
  ClipOptions clip;
  double hold_s = 0.5;  // the robot holds its goal this long at the end of the clip (s)
  int frame = -1;       // for .png: frame index (default: the middle of the motion)
  bool quiet = false;
};
// Simulates (MuJoCo tracking) and renders one trajectory, or two side by side as "A" and "B".
int RunRender(const RenderArgs& a);

struct BenchSimArgs {
  std::vector<std::string> tasks{"carry", "place", "handover"};
  int repeats = 20;        // executions of each planned trajectory
  int render_repeats = 3;  // clips per rendering case
  std::string json;
  std::string scratch;  // directory for the clips (default: a temporary one)
};
// Benchmarks execution (us per control step, real-time factor, MuJoCo's raw mj_step beside it)
// and rendering (render alone; render + encode end to end, both presets and containers).
int RunBenchSim(const BenchSimArgs& a);

struct TrainArgs {
  std::string robot;      // a shipped robot or a robot file; empty: jaco7
  TrainConfig config;     // its flags come from TrainConfig::Visit (TrainFlagNames)
  std::string label_log;  // default: OUT.labels.jsonl
  std::vector<std::string> tasks{"carry", "place", "handover"};  // their train instances
  PlannerOptions planner;
  std::string out;
  std::string rater = "simulated";  // or "external"
  std::string command;              // external rater program
  int protocol = 2;                 // external rater protocol (learn/raters.h)
  double beta = 5, lapse = 0.05;    // simulated rater
};
int RunTrain(const TrainArgs& a);
// The train subcommand's names for TrainConfig's fields (--cost for kind, --queries for
// strategy, --steps for neural.steps, ...): the flags themselves are made by CliFlags.
const CliFlags::Names& TrainFlagNames();

struct RunArgs {
  std::string file;
  RunOptions options;
  std::string video;  // --video: off, fast or study (empty: the file's)
  std::string robot;  // --robot: replaces the file's robot (empty: the file's)
  bool check_only = false;
};
// `stylecost run`: the run, then tools/cli/report.py's plots and report. 0 when every plan
// succeeded, 1 when some failed (the run is complete).
int RunExperimentCommand(const RunArgs& a);

struct StudyArgs {
  std::string run_dir;
  std::string online;  // --online FILE: the online section's keys (default: the run's own)
  bool export_only = false;
  ServerOptions server;
};
// `stylecost study`: serves the study pages until interrupted, or exports the answers.
int RunStudyCommand(const StudyArgs& a);

struct BenchLearnArgs {
  int count = 30;                  // planning instances per task
  std::vector<std::string> costs;  // cost files; default: train each style, both kinds
  std::vector<std::string> styles{"happy", "sad", "hesitant"};  // simulated raters to learn from
  // What to learn (Learner: kinds, neural:paper, neural:motion); empty: every registered kind.
  std::vector<std::string> learners;
  int learn_seeds = 1;     // costs learned per style and kind (seeds seed, seed+1, ...)
  int labels = 16;         // per learned cost
  std::string save_costs;  // directory: write each learned cost there (to replay failures)
  int nn_pairs = 1000;
  uint64_t seed = 1;
  std::string json;
};
// Benchmarks fitting (linear on 16 labels, neural on 1000 pairs) and planning with style costs
// against SSD alone.
int RunBenchLearn(const BenchLearnArgs& a);

// A learner of the benchmarks' --learners: a cost kind ("neural", "trajectory") or
// "neural:paper" / "neural:motion" (the network with those inputs). InputError naming `flag`.
struct Learner {
  std::string kind, inputs;
  bool pretrained = false;  // "+pretrained": the network starts from a body of the other styles
  void Apply(TrainConfig* c) const;  // sets the kind (and the network's inputs)
};
Learner ParseLearner(const std::string& s, const char* flag);

struct BenchQueriesArgs {
  // happy_sad: the 3 features [radius, height, orientation]; hesitant: with velocity (12 at T 10).
  std::vector<std::string> settings{"happy_sad", "hesitant"};
  std::vector<std::string> strategies{"random", "information_gain"};
  int seeds = 20;  // true weight vectors per setting
  std::vector<int> budgets{4, 8, 16, 32, 40, 64};
  double beta_scale = 2;  // rater beta = beta_scale / median |true cost difference| of paper pairs
  double lapse = 0.05;
  // Neural: held-out accuracy against the built-in simulated raters (0 seeds: skipped).
  int neural_seeds = 0;
  std::vector<int> neural_budgets{8, 16, 32, 64};
  std::vector<std::string> neural_strategies{"random"};
  // Learned costs held out against the raters, side by side: a kind ("neural", "trajectory"), or
  // "neural:paper" / "neural:motion" (the network with those inputs; plain "neural": --inputs).
  std::vector<std::string> learners{"neural"};
  std::vector<std::string> neural_styles;  // empty: every built-in style
  // Learners "...+pretrained" (neural only): each style's network starts from a body pretrained on
  // these styles' simulated labels except its own (pretrain_labels pairs each; OUT/bodies/).
  std::vector<std::string> pretrain_styles{"happy", "sad", "hesitant", "nervous"};
  int pretrain_labels = 256;
  int pretrain_steps = 2000;  // Adam steps of each body (the runs' own: --nn-steps)
  // What every run trains with (active pools, the featurized prior, the networks; flags from
  // TrainConfig's fields); each run sets its style, kind, features, labels, strategy and seeds.
  TrainConfig base;
  int heldout_pairs = 60;
  int jobs = 0;  // processes at once; 0: one per core
  uint64_t seed = 1;
  std::string out = "out/bench-queries";  // per-run files, bench_queries.json, plots
  bool plots = true;
};
// Label efficiency of the query strategies on the real pipeline (planned, executed in MuJoCo,
// scored on the tracked states): alignment of the learned featurized weights to known true
// weights, and the neural cost's held-out accuracy against the built-in raters.
int RunBenchQueries(const BenchQueriesArgs& a);

}  // namespace stylecost
