#include "learn/runner/job_pool.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "core/error.h"
#include "core/file_util.h"
#include "core/process.h"
#include "learn/raters.h"

namespace stylecost {
namespace {

// In the child: runs the job; its exit code.
int RunChild(size_t i, const PoolJob& j, const std::function<void(size_t)>& work,
             const JobPoolOptions& o) {
  int code = 0;
  std::string msg;
  try {
    work(i);
  } catch (const RaterError& e) {
    code = 4;
    msg = e.what();
  } catch (const InputError& e) {
    code = 2;
    msg = e.what();
  } catch (const std::exception& e) {
    code = 3;
    msg = e.what();
  }
  if (code != 0 && o.error_file) {
    try {
      WriteFileAtomic(o.error_file(j.key), msg + "\n");
    } catch (...) {
    }
  }
  return code;
}

std::string FailureMessage(const PoolJob& j, int code, const JobPoolOptions& o) {
  const std::string ef = o.error_file ? o.error_file(j.key) : "";
  std::string msg = !ef.empty() && PathExists(ef)
                        ? ReadFile(ef)
                        : "the job's process died (status " + std::to_string(code) + ")";
  while (!msg.empty() && msg.back() == '\n') msg.pop_back();
  return j.label + ": " + msg;
}

}  // namespace

void RunJobPool(const std::vector<PoolJob>& jobs, const std::function<void(size_t)>& work,
                const JobPoolOptions& o) {
  std::deque<size_t> todo;
  for (size_t i = 0; i < jobs.size(); ++i) todo.push_back(i);
  std::map<pid_t, size_t> running;
  std::string first_error;
  int first_code = 0;
  while (!todo.empty() || !running.empty()) {
    while ((first_error.empty() || o.keep_going) && !todo.empty() &&
           static_cast<int>(running.size()) < std::max(1, o.parallel)) {
      const size_t i = todo.front();
      todo.pop_front();
      // A killed run leaves no job behind (the child dies with us).
      const pid_t pid = ForkChild([&] { return RunChild(i, jobs[i], work, o); });
      if (o.on_start) o.on_start(jobs[i], pid);
      running[pid] = i;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0 && errno == EINTR) continue;
    if (pid < 0) break;
    if (pid == o.watched) {
      for (const auto& r : running) kill(r.first, SIGKILL);
      for (size_t k = 0; k < running.size(); ++k) waitpid(-1, nullptr, 0);
      if (o.on_watched_exit) o.on_watched_exit();
      // Nobody can answer the jobs' queries now: a rater failure (exit 4), like any other.
      throw RaterError("the labeling server stopped (status " + std::to_string(status) +
                       "); every answer given is kept: run the same command again to resume");
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const size_t i = it->second;
    running.erase(it);
    const int code = ExitCode(status);
    if (o.on_exit) o.on_exit(jobs[i], code);
    if (o.keep_going) continue;
    if (code != 0 && first_error.empty()) {
      first_error = FailureMessage(jobs[i], code, o);
      first_code = code;
    }
  }
  if (first_error.empty()) return;
  if (first_code == 4) throw RaterError(first_error);
  if (first_code == 2) throw InputError(first_error);
  throw std::runtime_error(first_error);
}

}  // namespace stylecost
