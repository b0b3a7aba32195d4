// The program's subcommands as a table: each entry declares its options on the program and
// returns what runs it, so that main() only parses and dispatches, and a test can build the same
// subcommand in-process (tests/tools/cli_test.cc).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <vector>

#include "core/planning/optimizer.h"
#include "learn/people/label_server.h"

namespace stylecost {

struct Subcommand {
  CLI::App* app = nullptr;   // parsed options
  std::function<int()> run;  // the exit code
};
using AddSubcommand = Subcommand (*)(CLI::App* program);

// Every subcommand, in the order `stylecost --help` lists them.
const std::vector<AddSubcommand>& Subcommands();

// Runs a parsed program's chosen subcommand; exit codes 0 (done), 1 (done with failures: plans,
// tracking), 2 (bad input, with the message), 3 (internal error), 4 (the rater failed).
int RunChosen(const std::vector<Subcommand>& subs);

// Options shared by several subcommands.
void AddPlannerOptions(CLI::App* c, PlannerOptions* p);
void AddServerOptions(CLI::App* c, ServerOptions* o);

// The entries (each in the file of its Run function).
Subcommand AddPlan(CLI::App* app);
Subcommand AddDemo(CLI::App* app);
Subcommand AddGenerate(CLI::App* app);
Subcommand AddCheckModel(CLI::App* app);
Subcommand AddSimulate(CLI::App* app);
Subcommand AddRender(CLI::App* app);
Subcommand AddTrain(CLI::App* app);
Subcommand AddPretrain(CLI::App* app);
Subcommand AddRun(CLI::App* app);
Subcommand AddLabel(CLI::App* app);
Subcommand AddStudy(CLI::App* app);
Subcommand AddStudio(CLI::App* app);
Subcommand AddSweep(CLI::App* app);
Subcommand AddSweepReport(CLI::App* app);
Subcommand AddBenchPlan(CLI::App* app);
Subcommand AddBenchSim(CLI::App* app);
Subcommand AddBenchLearn(CLI::App* app);
Subcommand AddBenchQueries(CLI::App* app);
Subcommand AddBenchDistances(CLI::App* app);

}  // namespace stylecost
