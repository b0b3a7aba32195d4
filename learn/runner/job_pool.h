// A pool of forked jobs: each job runs in its own process, `parallel` at a time, so that Ipopt,
// MuJoCo's callbacks and the raters share no state and a job's result depends only on its own
// inputs. The pool knows nothing of styles: a job is a key and a callback.
#pragma once

#include <sys/types.h>

#include <functional>
#include <string>
#include <vector>

#include "learn/runner/run_dir.h"

namespace stylecost {

struct PoolJob {
  std::string key;    // names its error file
  std::string label;  // for progress lines ("sad/featurized")
};

struct JobPoolOptions {
  int parallel = 1;  // processes at once (>= 1)
  // A job that throws writes its message to error_file(key) and exits with 2 (InputError),
  // 4 (RaterError) or 3 (anything else); the pool rethrows the first failure as that type.
  std::function<std::string(const std::string& key)> error_file;
  // A process (the labeling server) whose exit stops the pool: nobody can answer the jobs then.
  pid_t watched = -1;
  std::function<void()> on_watched_exit;  // called (the process is reaped) before the throw
  std::function<void(const PoolJob&, pid_t)> on_start;    // progress
  std::function<void(const PoolJob&, int code)> on_exit;  // each job's exit code as it ends
  // Run every job whatever the others' exit codes, and throw none (the caller reads on_exit).
  bool keep_going = false;
};

// Runs work(i) for every job i in a child process (core/process.h: it dies with us); returns
// when all have ended. Throws the first
// failure (naming the job's label) after the running jobs ended, or std::runtime_error at once
// (running jobs killed) when the watched process exits.
void RunJobPool(const std::vector<PoolJob>& jobs, const std::function<void(size_t)>& work,
                const JobPoolOptions& o);

}  // namespace stylecost
