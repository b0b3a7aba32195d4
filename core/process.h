// Child processes, POSIX: the one helper every part of stylecost forks through (the report
// script, external raters, the labeling server, the learning jobs, local sweep points), and
// running a program to collect what it prints.
#pragma once

#include <sys/types.h>

#include <functional>
#include <string>
#include <vector>

namespace stylecost {

struct ChildOptions {
  bool die_with_parent = true;      // PR_SET_PDEATHSIG SIGKILL: a killed stylecost leaves no child
  bool own_group = false;           // its own process group, so that killing -pid ends its children
  int in = -1, out = -1, err = -1;  // descriptors that become its 0, 1, 2 (-1: inherited)
  std::vector<int> close;           // descriptors the child closes (the parent's pipe ends)
};

// Forks after flushing stdio; the child runs body() and _exits with what it returns. Throws
// std::runtime_error when fork fails.
pid_t ForkChild(const std::function<int()>& body, const ChildOptions& o = {});
// Forks and execs argv (argv[0] looked up in PATH); the child exits 127 when exec fails.
pid_t SpawnProgram(const std::vector<std::string>& argv, const ChildOptions& o = {});

struct ProgramRun {
  bool started = false;  // false: fork or exec failed (output empty)
  int exit_code = -1;    // its exit status, 128 + signal when killed, -1 when it did not start
  std::string output;    // stdout (and stderr when merged), trailing newlines removed
};

// Runs argv[0] (looked up in PATH) with argv; waits for it. merge_stderr: its stderr goes to
// output too, else to /dev/null.
ProgramRun RunProgram(const std::vector<std::string>& argv, bool merge_stderr);

// The exit code of a waitpid status: the program's, or 128 + the signal that killed it.
int ExitCode(int status);

}  // namespace stylecost
