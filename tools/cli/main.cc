// stylecost: the command-line program. The subcommands are a table (tools/cli/subcommand.h);
// each is declared and run in its own file.
#include <signal.h>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include "tools/cli/subcommand.h"

using namespace stylecost;

namespace {

pid_t main_pid = 0;

// SIGINT and SIGTERM: say how to go on (runs resume from their files), then die of the signal;
// the forked jobs and scripts end with us (PR_SET_PDEATHSIG).
void OnInterrupt(int sig) {
  if (getpid() == main_pid) {
    const char msg[] = "\ninterrupted; run the same command again to resume\n";
    if (::write(2, msg, sizeof msg - 1) < 0) {
    }
  }
  signal(sig, SIG_DFL);
  raise(sig);
}

}  // namespace

int main(int argc, char** argv) {
  main_pid = getpid();
  signal(SIGINT, OnInterrupt);
  signal(SIGTERM, OnInterrupt);
  CLI::App app{"stylecost: robot motion style as trajectory-optimization costs"};
  app.require_subcommand(1);
  std::vector<Subcommand> subs;
  for (AddSubcommand add : Subcommands()) subs.push_back(add(&app));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  return RunChosen(subs);
}
