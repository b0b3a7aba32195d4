// core/process: running a program and collecting its output.
#include "core/process.h"

#include <catch2/catch.hpp>

using namespace stylecost;

TEST_CASE("RunProgram: output, exit code, stderr merged or dropped, a missing program") {
  const ProgramRun a = RunProgram({"sh", "-c", "echo out; echo err >&2; exit 3"}, false);
  CHECK(a.started);
  CHECK(a.exit_code == 3);
  CHECK(a.output == "out");
  CHECK(RunProgram({"sh", "-c", "echo out; echo err >&2"}, true).output == "out\nerr");
  const ProgramRun b = RunProgram({"/nonexistent/program"}, true);
  CHECK_FALSE(b.started);
  CHECK(b.exit_code == 127);
}
