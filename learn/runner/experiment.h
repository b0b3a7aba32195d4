// The runner behind `stylecost run`: the paper's whole pipeline. For each style and learned cost
// type, the learning loop of Section II-D; then, on every held-out start/goal, planning with each
// learned cost and SSD, execution in MuJoCo, videos; then the two studies with simulated
// participants, the held-out preference accuracy and learning curves, the statistics. This file
// only sequences the steps; each lives in its own file of learn/runner/ (see its README).
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "learn/people/label_server.h"
#include "learn/runner/experiment_config.h"

namespace stylecost {

class DirLock;

struct RunOptions {
  std::string out;                 // overrides the file's output directory
  int jobs = -1;                   // overrides the file's jobs (-1: keep)
  std::optional<VideoMode> video;  // overrides the file's video mode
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
  // The run directory stays locked (DirLock) while the caller holds this: the report and the
  // manifest's last additions are written under the same lock as the run.
  std::shared_ptr<DirLock> lock;
};

// Runs the experiment; resumes an earlier, interrupted run of the same configuration in the
// output directory. Writes every data file, metrics.json and stats.json; the plots and the
// HTML report are tools/cli/report.py's (tools/cli/report_script.h runs it). Throws InputError for
// bad input and RaterError when a rater fails (every answer given before is in the run's label
// logs).
RunSummary RunExperiment(const ExperimentConfig& c, const RunOptions& o);

}  // namespace stylecost
