// stylecost studio: the live style studio (tools/studio/studio.h) on a local web page.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "core/error.h"
#include "tools/cli/cli_flags.h"
#include "tools/cli/subcommand.h"
#include "tools/studio/studio_server.h"

namespace fs = std::filesystem;

namespace stylecost {

namespace {
struct StudioArgs {
  StudioOptions studio;
  StudioServerOptions server;
  std::string run_dir;
};

int RunStudio(StudioArgs a) {
  if (!a.run_dir.empty()) {
    // Every learned cost of a run (RUN_DIR/costs/*.cost.json), in name order, weight 0 but the
    // first: the person raises the ones to blend.
    const fs::path dir = fs::path(a.run_dir) / "costs";
    if (!fs::is_directory(dir))
      throw InputError("--run: " + a.run_dir + " has no costs/ folder (is it a run directory?)");
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string n = e.path().filename().string();
      if (n.size() > 10 && n.substr(n.size() - 10) == ".cost.json") files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    if (files.empty()) throw InputError("--run: " + dir.string() + " holds no .cost.json files");
    for (size_t i = 0; i < files.size(); ++i)
      a.studio.costs.push_back(files[i] + (i == 0 ? ":1" : ":0"));
  }
  std::fprintf(stderr, "studio: loading %zu task(s) and %zu cost(s)...\n", a.studio.tasks.size(),
               a.studio.costs.size());
  Studio studio(a.studio);
  StudioServer server(&studio, a.server);
  server.Bind();
  std::fprintf(stderr, "studio: open %s\n(stop with Ctrl-C%s)\n", server.Url().c_str(),
               a.studio.out.empty() ? "; exports are off: give --out DIR"
                                    : ("; exports go to " + a.studio.out).c_str());
  server.Serve();
  return 0;
}
}  // namespace

Subcommand AddStudio(CLI::App* app) {
  auto a = std::make_shared<StudioArgs>();
  auto* c = app->add_subcommand(
      "studio",
      "A local web page that blends learned costs with sliders and replans, tracks and replays "
      "the motion in 3D as you move them");
  c->add_option("--cost", a->studio.costs,
                "Learned cost files, one slider each, as FILE.json[:WEIGHT] (the slider's start; "
                "repeat the flag), or a blend file BLEND.yaml (an export's); none: SSD alone");
  c->add_option("--run", a->run_dir, "A run directory: a slider for each of its learned costs");
  c->add_option("--robot", a->studio.robot,
                "Robot: a shipped robot (jaco7, panda, ur5e) or a robot file (.yaml); default "
                "jaco7");
  c->add_option("--task", a->studio.tasks, "Tasks (names or files; default carry place handover)");
  c->add_option("--lambda", a->studio.lambda, "SSD's weight at the start")
      ->check(RuleCheck(Rule::NonNegative()));
  c->add_option("-o,--out", a->studio.out, "Directory for exported motions and videos");
  c->add_option("--fps", a->studio.fps, "Frames per second sent to the 3D view")
      ->check(CLI::Range(1.0, 120.0));
  c->add_option("--bind", a->server.bind, "Address to listen on (default 127.0.0.1)");
  c->add_option("--port", a->server.port, "Port (0: any free port)")->check(CLI::Range(0, 65535));
  c->add_option("--token", a->server.token, "Access token (default: random)");
  c->add_flag("--log-requests", a->server.log_requests, "Print each request");
  AddPlannerOptions(c, &a->studio.planner);
  return {c, [a] { return RunStudio(*a); }};
}

}  // namespace stylecost
