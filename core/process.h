// Running a program (no shell: argv as given) and collecting what it prints. POSIX.
#pragma once

#include <string>
#include <vector>

namespace stylecost {

struct ProgramRun {
  bool started = false;  // false: fork or exec failed (output empty)
  int exit_code = -1;    // its exit status, 128 + signal when killed, -1 when it did not start
  std::string output;    // stdout (and stderr when merged), trailing newlines removed
};

// Runs argv[0] (looked up in PATH) with argv; waits for it. merge_stderr: its stderr goes to
// output too, else to /dev/null.
ProgramRun RunProgram(const std::vector<std::string>& argv, bool merge_stderr);

}  // namespace stylecost
