#include "core/process.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <stdexcept>

namespace stylecost {

pid_t ForkChild(const std::function<int()>& body, const ChildOptions& o) {
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid > 0) {
    if (o.own_group) setpgid(pid, pid);  // also here: no race with the child's own call
    return pid;
  }
  if (o.die_with_parent) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(3);  // the parent died before prctl
  }
  if (o.own_group) setpgid(0, 0);
  if (o.in >= 0) dup2(o.in, 0);
  if (o.out >= 0) dup2(o.out, 1);
  if (o.err >= 0) dup2(o.err, 2);
  for (int fd : o.close) close(fd);
  int code = 3;
  try {
    code = body();
  } catch (...) {
  }
  std::fflush(stdout);
  std::fflush(stderr);
  _exit(code);
}

pid_t SpawnProgram(const std::vector<std::string>& argv, const ChildOptions& o) {
  if (argv.empty()) throw std::invalid_argument("SpawnProgram: no program");
  return ForkChild(
      [&argv] {
        std::vector<char*> args;
        for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
        args.push_back(nullptr);
        execvp(args[0], args.data());
        return 127;
      },
      o);
}

int ExitCode(int status) {
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

ProgramRun RunProgram(const std::vector<std::string>& argv, bool merge_stderr) {
  ProgramRun r;
  int fds[2];
  if (argv.empty() || pipe(fds) != 0) return r;
  const int devnull = merge_stderr ? -1 : open("/dev/null", O_WRONLY);
  ChildOptions o;
  o.out = fds[1];
  o.err = merge_stderr ? fds[1] : devnull;
  o.close = {fds[0], fds[1]};
  if (devnull >= 0) o.close.push_back(devnull);
  pid_t pid = -1;
  try {
    pid = SpawnProgram(argv, o);  // ends with us (tools/cli/report.py after a kill of stylecost)
  } catch (const std::runtime_error&) {
  }
  close(fds[1]);
  if (devnull >= 0) close(devnull);
  if (pid < 0) {
    close(fds[0]);
    return r;
  }
  char buf[4096];
  ssize_t n;
  while ((n = read(fds[0], buf, sizeof buf)) > 0) r.output.append(buf, n);
  close(fds[0]);
  int st = 0;
  waitpid(pid, &st, 0);
  r.exit_code = ExitCode(st);
  r.started = r.exit_code != 127;
  while (!r.output.empty() && (r.output.back() == '\n' || r.output.back() == ' '))
    r.output.pop_back();
  return r;
}

}  // namespace stylecost
