// The bench-plan subcommand: median solve time, success and each plan's figures on
// generated instances.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <random>

#include "core/error.h"
#include "core/file_util.h"
#include "core/trajectory_io.h"
#include "learn/styles.h"
#include "learn/trainer.h"
#include "tasks/robot_file.h"
#include "tasks/task.h"
#include "tools/cli/command_util.h"
#include "tools/cli/commands.h"
#include "tools/cli/subcommand.h"

namespace fs = std::filesystem;

namespace stylecost {

int RunBench(const BenchArgs& a) {
  if (a.only >= a.count)
    throw InputError("--only " + std::to_string(a.only) + ": expected an instance index below -n " +
                     std::to_string(a.count));
  nlohmann::json report = {{"benchmark", "plan"},
                           {"seed", a.seed},
                           {"count", a.count},
                           {"cost", a.cost},
                           {"robot", a.robot.empty() ? std::string(kDefaultRobot) : a.robot},
                           {"lambda", a.lambda},
                           {"margin_m", a.planner.path.margin},
                           {"samples_per_segment", a.planner.path.samples_per_segment},
                           {"results", nlohmann::json::array()}};
  std::printf("%-10s %4s %6s %9s %9s %9s %9s %8s %8s %8s %8s %7s %7s\n", "task", "T", "n",
              "success", "median_ms", "p90_ms", "max_ms", "med_iter", "eval_ms", "check_ms",
              "dist_k", "gen_s", "unreach");
  std::map<int, std::vector<double>> pooled;  // solve times over all tasks, by T
  std::map<int, int> pooled_ok;
  for (const std::string& name : a.tasks) {
    const Task task = LoadTask(ResolveTaskPath(name));
    const auto model = LoadScene(task.scene_path, a.robot);
    const auto g0 = std::chrono::steady_clock::now();
    // Instances are drawn until `count` are reachable; the unreachable draws are reported.
    GenerateStats gen;
    const auto instances = GenerateInstances(task, model->world(), a.count, a.seed, {}, &gen);
    const double gen_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - g0).count();
    const bool tty = isatty(fileno(stderr));
    WeightedSumCost cost = MakeCost(a.cost, model->world().robot, a.lambda);
    for (int T : a.T) MakeCost(a.cost, model->world().robot, a.lambda, T);  // T must fit the cost
    Planner planner(model->world(), a.planner);
    for (int T : a.T) {
      std::vector<double> times, iters, evals, checks, queries,
          fcl_queries;                                 // ms; eval: costs, constraints
      nlohmann::json plans = nlohmann::json::array();  // each plan's figures (also failed ones)
      int stalled = 0;
      int ok = 0;
      std::map<std::string, int> statuses;
      for (size_t i = 0; i < instances.size(); ++i) {
        if (a.only >= 0 && static_cast<int>(i) != a.only) continue;
        const SolveResult r =
            planner.Plan(cost, instances[i].start, instances[i].goal, T, task.duration,
                         task.name + "/" + instances[i].name, nullptr);
        times.push_back(1e3 * r.wall_time_s);
        plans.push_back({{"instance", i},
                         {"status", ToString(r.status)},
                         {"ms", 1e3 * r.wall_time_s},
                         {"iterations", r.iterations},
                         {"distance_queries", r.narrow_queries},
                         {"fcl_queries", r.fcl_queries},
                         {"pairs_used", r.pairs_used},
                         {"constraint_rows", r.constraint_rows},
                         {"restarts", r.restarts},
                         {"stalled", r.stalled},
                         {"samples_per_segment", r.samples_per_segment},
                         {"cost", r.cost},
                         {"message", r.message}});
        stalled += r.stalled;
        iters.push_back(r.iterations);
        evals.push_back(1e3 * r.eval_time_s);
        checks.push_back(1e3 * r.check_time_s);
        queries.push_back(static_cast<double>(r.narrow_queries));
        fcl_queries.push_back(static_cast<double>(r.fcl_queries));
        pooled[T].push_back(1e3 * r.wall_time_s);
        pooled_ok[T] += r.ok();
        ok += r.ok();
        statuses[ToString(r.status)]++;
        // A terminal gets one line rewritten in place; a log gets a line per 10%.
        const size_t n = instances.size();
        if (tty)
          std::fprintf(stderr, "\r%s T=%d: %zu/%zu", name.c_str(), T, i + 1, n);
        else if ((i + 1) * 10 / n != i * 10 / n)
          std::fprintf(stderr, "%s T=%d: %zu/%zu\n", name.c_str(), T, i + 1, n);
      }
      if (tty) std::fprintf(stderr, "\r%*s\r", 40, "");
      const double rate = ok / static_cast<double>(times.size());
      std::printf("%-10s %4d %6zu %8.1f%% %9.2f %9.2f %9.2f %8.0f %8.2f %8.2f %8.2f %7.2f %7d\n",
                  name.c_str(), T, times.size(), 100 * rate, Median(times), Quantile(times, 0.9),
                  *std::max_element(times.begin(), times.end()), Median(iters), Median(evals),
                  Median(checks), 1e-3 * Median(queries), gen_s, gen.unreachable);
      report["results"].push_back({{"task", name},
                                   {"T", T},
                                   {"n", times.size()},
                                   {"success_rate", rate},
                                   {"median_ms", Median(times)},
                                   {"p90_ms", Quantile(times, 0.9)},
                                   {"max_ms", *std::max_element(times.begin(), times.end())},
                                   {"median_iterations", Median(iters)},
                                   {"median_eval_ms", Median(evals)},
                                   {"median_check_ms", Median(checks)},
                                   {"median_distance_queries", Median(queries)},
                                   {"median_fcl_queries", Median(fcl_queries)},
                                   {"statuses", statuses},
                                   {"generator_draws", gen.draws},
                                   {"unreachable_draws", gen.unreachable},
                                   {"stalled", stalled},
                                   {"plans", plans},
                                   {"times_ms", times}});
    }
  }
  report["pooled"] = nlohmann::json::array();
  for (const auto& [T, times] : pooled) {  // the figure the speed targets are about
    const double rate = pooled_ok[T] / static_cast<double>(times.size());
    std::printf("%-10s %4d %6zu %8.1f%% %9.2f %9.2f %9.2f\n", "all", T, times.size(), 100 * rate,
                Median(times), Quantile(times, 0.9), *std::max_element(times.begin(), times.end()));
    report["pooled"].push_back({{"T", T},
                                {"n", times.size()},
                                {"success_rate", rate},
                                {"median_ms", Median(times)},
                                {"p90_ms", Quantile(times, 0.9)}});
  }
  if (!a.json.empty()) WriteFileAtomic(a.json, report.dump(2) + "\n");
  return 0;
}

Subcommand AddBenchPlan(CLI::App* app) {
  auto bench = std::make_shared<BenchArgs>();
  auto* b = app->add_subcommand(
      "bench-plan", "Benchmark planning: median solve time and success rate on random instances");
  b->add_option("--tasks", bench->tasks, "Tasks")->delimiter(',');
  b->add_option("--robot", bench->robot,
                "Robot: a shipped robot (jaco7, panda, ur5e) or a robot file (.yaml); default "
                "jaco7");
  b->add_option("--T", bench->T, "Waypoint counts")->delimiter(',')->check(CLI::Range(3, 1000));
  b->add_option("-n,--count", bench->count, "Instances per task")->check(CLI::Range(1, 100000));
  b->add_option("--seed", bench->seed, "Random seed");
  b->add_option("--json", bench->json, "Write the figures to this JSON file");
  b->add_option("--cost", bench->cost, "ssd, or a learned cost file (.json)");
  b->add_option("--lambda", bench->lambda, "Weight of SSD beside a style cost")
      ->check(RuleCheck(Rule::NonNegative()));
  b->add_option("--only", bench->only,
                "Plan only the K-th generated instance of each task (0-based; the same instances "
                "as without it), to study one slow solve with --ipopt-print-level")
      ->check(CLI::NonNegativeNumber);
  AddPlannerOptions(b, &bench->planner);

  return {b, [bench] { return RunBench(*bench); }};
}

}  // namespace stylecost
