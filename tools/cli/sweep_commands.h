// `stylecost sweep`, `stylecost run --sweep DIR --index I` and `stylecost sweep-report`: the
// commands over learn/runner/sweep.h. A local sweep runs each point as its own `stylecost run`
// process; a Slurm sweep is an sbatch array of the same command plus an aggregation job.
#pragma once

#include <string>

namespace stylecost {

struct SweepArgs {
  std::string file;  // the sweep YAML
  std::string out;   // the sweep directory
  bool local = false;
  int parallel = 1;  // --local -j: points at once
  bool slurm = false, submit = false;
  std::string partition, time, mem;
  int cpus_per_task = 1, max_parallel = 0;  // 0: no limit on tasks at once
  std::string program;  // the stylecost executable the points run (default: this program)
  bool quiet = false;
};
// Expands the sweep (a no-op for the same sweep), then runs it locally and aggregates, or writes
// (and with submit, submits) the Slurm scripts. 0 when every point completed (or was submitted).
int RunSweepCommand(const SweepArgs& a);

struct SweepPointArgs {
  std::string dir;
  int index = -1;
  int jobs =
      -1;  // the point's learning jobs (-1: SLURM_CPUS_PER_TASK under Slurm, else the file's)
  bool quiet = false;
};
// Runs one point (skips it when complete, resumes it when interrupted), records its status, then
// its plots and report. The exit code of `stylecost run`.
int RunSweepPointCommand(const SweepPointArgs& a);

// sweep_metrics.csv, the plots (DIR/plots/*.png) and DIR/sweep.html of a sweep's complete
// points. 0 when every point is complete, 1 when some are not (the report shows those that are).
int RunSweepReportCommand(const std::string& dir);

}  // namespace stylecost
