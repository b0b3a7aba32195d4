// Shared helpers for the tests above core: shipped scenes (MuJoCo) and the core helpers.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <string>

#include "sim/mujoco_model.h"
#include "tasks/task.h"
#include "tests/core/core_test_util.h"

namespace stylecost::test {

inline std::string ScenePath(const std::string& name) {
  return DefaultAssetsDir() + "/scenes/" + name + "/scene.xml";
}

// The stylecost program of this build (tests/test_binary.cc; stylecost_tests only).
const char* StylecostBinary();

struct ShRun {
  int code;         // exit status
  std::string out;  // stdout and stderr
};
// Runs the stylecost program with `args` (through /bin/sh, so quoting and redirections work).
inline ShRun Sh(const std::string& args) {
  const std::string cmd = std::string(StylecostBinary()) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int st = pclose(p);
  return {WEXITSTATUS(st), out};
}

}  // namespace stylecost::test
