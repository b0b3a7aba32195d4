// The benchmark subcommands bench-sim and bench-learn (bench-plan: bench_plan.cc).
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

int RunBenchSim(const BenchSimArgs& a) {
  nlohmann::json report = {{"benchmark", "sim"}, {"repeats", a.repeats}};
  std::printf("Execution (PD tracking in MuJoCo, contacts on), median over instances x %d runs\n",
              a.repeats);
  std::printf("%-10s %4s %10s %10s %12s %14s\n", "task", "n", "us/step", "RTF", "sim_s",
              "raw mj_step us");
  std::vector<TrackedMotion> carry_motions;
  std::shared_ptr<const MujocoModel> carry_model;
  for (const std::string& name : a.tasks) {
    const Task task = LoadTask(ResolveTaskPath(name));
    const auto model = LoadScene(task.scene_path);
    const auto instances = ResolveInstances(task, model->world(), 1);
    WeightedSumCost cost = MakeCost("ssd", model->world().robot);
    Planner planner(model->world(), PlannerOptions{});
    std::vector<double> us, rtf, raw;
    double sim_s = 0;
    for (const Instance& inst : instances) {
      Trajectory traj;
      const SolveResult r = planner.Plan(cost, inst.start, inst.goal, task.T, task.duration,
                                         task.name + "/" + inst.name, &traj);
      if (!r.ok()) continue;
      for (int k = 0; k < a.repeats; ++k) {
        TrackedMotion m = Execute(*model, traj);
        us.push_back(m.report.step_time_us);
        rtf.push_back(m.report.real_time_factor);
        sim_s = m.report.simulated_s;
        raw.push_back(MeasureMjStepUs(*model, m));
        if (name == "carry" && k == 0 && inst.split == "held_out") {
          carry_motions.push_back(Execute(*model, traj, TrackingOptions{10, 1, true, 0.5}));
          carry_model = model;
        }
      }
    }
    std::printf("%-10s %4zu %10.2f %10.0f %12.2f %14.2f\n", name.c_str(), instances.size(),
                Median(us), Median(rtf), sim_s, Median(raw));
    report["execution"].push_back({{"task", name},
                                   {"trajectories", instances.size()},
                                   {"median_us_per_step", Median(us)},
                                   {"median_real_time_factor", Median(rtf)},
                                   {"simulated_s", sim_s},
                                   {"raw_mj_step_us", Median(raw)}});
  }
  if (carry_motions.empty()) {
    if (!a.json.empty()) WriteFileAtomic(a.json, report.dump(2) + "\n");
    return 0;
  }
  // Rendering on carry's held-out motion (with a 0.5 s hold).
  const std::string dir =
      a.scratch.empty()
          ? (fs::temp_directory_path() / ("stylecost_bench_" + std::to_string(getpid()))).string()
          : a.scratch;
  MakeDirectories(dir);
  const TrackedMotion& m = carry_motions[0];
  const TrackedMotion& m2 = carry_motions.size() > 1 ? carry_motions[1] : carry_motions[0];
  std::printf("\nRendering carry/%s: %d frames at 640x480 30 fps, median of %d\n", "held_out",
              ClipFrameCount({&m}, 30), a.render_repeats);
  std::printf("%-42s %8s %8s %8s %9s %9s\n", "case", "fps", "wall_s", "setup_s", "render_s",
              "encode_s");
  struct Case {
    const char* name;
    RenderPreset preset;
    std::string ext;
    bool sbs;
  };
  const Case cases[] = {
      {"render only, fast", RenderPreset::kFast, "", false},
      {"render only, study", RenderPreset::kStudy, "", false},
      {"render+encode fast, mp4", RenderPreset::kFast, ".mp4", false},
      {"render+encode fast, webm", RenderPreset::kFast, ".webm", false},
      {"render+encode study, mp4", RenderPreset::kStudy, ".mp4", false},
      {"render+encode study, webm", RenderPreset::kStudy, ".webm", false},
      {"side-by-side fast, mp4 (1280x480)", RenderPreset::kFast, ".mp4", true},
      {"render+encode fast, mp4, reused renderer", RenderPreset::kFast, ".mp4", false}};
  Renderer reused(*carry_model, 640, 480, 1, RenderPreset::kFast, "front");
  for (const Case& c : cases) {
    std::vector<double> fps, wall, ren, enc, setup;
    for (int k = 0; k < a.render_repeats; ++k) {
      ClipStats s;
      if (c.ext.empty()) {
        const auto t0 = std::chrono::steady_clock::now();
        Renderer r(*carry_model, 640, 480, 1, c.preset, "front");
        s.setup_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const int n = ClipFrameCount({&m}, 30);
        Image im;
        std::vector<View> v(1);
        for (int i = 0; i < n; ++i) {
          v[0].q = m.JointsAt(i / 30.0);
          r.Render(v, &im);
        }
        s.frames = n;
        s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        s.render_s = s.wall_s;
      } else {
        ClipOptions o;
        o.preset = c.preset;
        const std::string out = dir + "/clip" + c.ext;
        std::vector<const TrackedMotion*> ms{&m};
        std::vector<std::string> labels{""};
        if (c.sbs) {
          ms.push_back(&m2);
          labels = {"A", "B"};
        }
        if (std::string(c.name).find("reused") != std::string::npos) {
          s = RenderClip(&reused, ms, labels, out, o);
        } else {
          s = RenderClip(*carry_model, ms, labels, out, o);
        }
      }
      fps.push_back(s.fps());
      wall.push_back(s.wall_s);
      ren.push_back(s.render_s);
      enc.push_back(s.encode_s);
      setup.push_back(s.setup_s);
    }
    std::printf("%-42s %8.1f %8.3f %8.3f %9.3f %9.3f\n", c.name, Median(fps), Median(wall),
                Median(setup), Median(ren), Median(enc));
    report["rendering"].push_back({{"case", c.name},
                                   {"frames", ClipFrameCount({&m}, 30)},
                                   {"median_fps", Median(fps)},
                                   {"median_wall_s", Median(wall)},
                                   {"median_render_s", Median(ren)},
                                   {"median_encode_s", Median(enc)},
                                   {"median_setup_s", Median(setup)}});
  }
  if (a.scratch.empty()) fs::remove_all(dir);
  if (!a.json.empty()) WriteFileAtomic(a.json, report.dump(2) + "\n");
  return 0;
}

int RunBenchLearn(const BenchLearnArgs& a) {
  nlohmann::json report = {{"benchmark", "learn"}, {"seed", a.seed}};
  const Task carry = LoadTask(ResolveTaskPath("carry"));
  const auto carry_model = LoadScene(carry.scene_path);
  const auto robot = std::make_shared<RobotModel>(carry_model->world().robot);
  std::mt19937_64 rng(a.seed);
  // Random labelled pairs of random smooth motions (states by forward kinematics).
  auto random_states = [&]() {
    std::normal_distribution<double> n(0, 0.5);
    Eigen::VectorXd s(robot->dof()), g(robot->dof());
    for (int j = 0; j < robot->dof(); ++j) {
      s[j] = robot->home[j] + n(rng);
      g[j] = robot->home[j] + n(rng);
    }
    return KinematicStates(
        *robot, StraightLine(s, g, 10) + SmoothPerturbation(robot->dof(), 10, 0.8, &rng));
  };
  std::vector<LabeledPair> pairs(std::max(16, a.nn_pairs));
  std::bernoulli_distribution coin(0.5);
  for (auto& p : pairs) {
    p.a = random_states();
    p.b = random_states();
    p.choice = coin(rng) ? Choice::kA : Choice::kB;
  }
  std::printf("Fitting (median of repeated fits)\n");
  {
    const std::vector<std::string> feats = DefaultFeatures("sad");
    FeaturizedCost probe(robot, feats, Eigen::VectorXd::Zero(3), 10);
    std::vector<Eigen::VectorXd> pa, pb;
    std::vector<Choice> ch;
    for (int i = 0; i < 16; ++i) {
      pa.push_back(probe.Features(pairs[i].a));
      pb.push_back(probe.Features(pairs[i].b));
      ch.push_back(pairs[i].choice);
    }
    std::vector<double> ms;
    for (int k = 0; k < 200; ++k) {
      FitReport r;
      FitLinear(pa, pb, ch, 1e-4, &r);
      ms.push_back(1e3 * r.seconds);
    }
    std::printf("  linear cost, 16 labels:      %8.3f ms\n", Median(ms));
    report["fit_linear_16_ms"] = Median(ms);
    std::vector<Eigen::VectorXd> d;
    for (int i = 0; i < 16; ++i) d.push_back(pb[i] - pa[i]);
    std::vector<double> post_ms;
    for (int k = 0; k < 50; ++k)
      post_ms.push_back(1e3 * SampleLinearPosterior(d, ch, 3, PosteriorOptions{}, k).seconds);
    std::printf("  posterior, 16 labels:        %8.3f ms (%d samples)\n", Median(post_ms),
                PosteriorOptions{}.samples);
    report["posterior_16_ms"] = Median(post_ms);
  }
  {
    std::vector<double> s;
    const std::vector<LabeledPair> train(pairs.begin(), pairs.begin() + a.nn_pairs);
    for (int k = 0; k < 3; ++k) {
      FitReport r;
      NeuralTrainOptions o;
      o.seed = a.seed + k;
      FitNeural(robot, train, o, &r);
      s.push_back(r.seconds);
    }
    const NeuralTrainOptions o;
    std::printf(
        "  neural cost, %d pairs:     %8.3f s (%d Adam steps of %d pairs, %d rotated "
        "copies each)\n",
        a.nn_pairs, Median(s), o.steps, o.batch, o.rotations);
    report["fit_neural_pairs"] = a.nn_pairs;
    report["fit_neural_s"] = Median(s);
  }
  // Costs to plan with.
  std::vector<std::pair<std::string, StyleCost>> costs;
  if (a.costs.empty()) {
    const auto scenes = LoadTrainingScenes({"carry", "place", "handover"}, {}, PlannerOptions{});
    const std::vector<std::string> learners = a.learners.empty() ? CostKindNames() : a.learners;
    for (const std::string& l : learners) ParseLearner(l, "--learners");
    for (const std::string& style : a.styles)
      for (const std::string& kind : learners)
        for (int k = 0; k < a.learn_seeds; ++k) {
          TrainOptions o;
          o.config.style = style;
          ParseLearner(kind, "--learners").Apply(&o.config);
          o.config.labels = a.labels;
          o.config.seed = a.seed + k;
          SimulatedRater rater(style, 5, 0.05, o.config.seed);
          std::fprintf(stderr, "training a %s %s cost (%d simulated labels, seed %llu)...\n",
                       kind.c_str(), style.c_str(), a.labels,
                       static_cast<unsigned long long>(o.config.seed));
          costs.push_back({kind + " " + style + " (" + std::to_string(a.labels) + " labels, seed " +
                               std::to_string(o.config.seed) + ")",
                           TrainStyleCost(o, scenes, &rater).cost});
          if (!a.save_costs.empty()) {
            MakeDirectories(a.save_costs);
            SaveStyleCost(a.save_costs + "/" + kind + "_" + style + "_seed" +
                              std::to_string(o.config.seed) + ".json",
                          costs.back().second, robot->joint_names);
          }
        }
  } else {
    for (const auto& f : a.costs) costs.push_back({f, LoadStyleCost(f, robot)});
  }
  std::printf("\nPlanning at T = 10, %d random instances per task (median ms, success)\n", a.count);
  const bool wide = costs.size() <= 3;  // one column per cost; else one row per task and cost
  if (wide) {
    std::printf("%-10s %16s", "task", "ssd");
    for (const auto& c : costs) std::printf(" %30s", c.first.c_str());
    std::printf("\n");
  }
  std::vector<std::vector<double>> pooled(costs.size() + 1);  // solve times over all tasks
  int style_solves = 0, style_ok = 0;
  nlohmann::json failures = nlohmann::json::array();
  for (const char* name : {"carry", "place", "handover"}) {
    const Task task = LoadTask(ResolveTaskPath(name));
    const auto model = LoadScene(task.scene_path);
    const auto inst = GenerateInstances(task, model->world(), a.count, a.seed);
    Planner planner(model->world(), PlannerOptions{});
    auto run = [&](const WeightedSumCost& cost, const std::string& label, double* rate,
                   std::vector<double>* all) {
      std::vector<double> t;
      int ok = 0;
      for (const Instance& i : inst) {
        const SolveResult r =
            planner.Plan(cost, i.start, i.goal, 10, task.duration, i.name, nullptr);
        t.push_back(1e3 * r.wall_time_s);
        ok += r.ok();
        if (!r.ok())
          failures.push_back({{"task", name},
                              {"instance", i.name},
                              {"cost", label},
                              {"status", ToString(r.status)},
                              {"message", r.message}});
      }
      *rate = ok / static_cast<double>(inst.size());
      all->insert(all->end(), t.begin(), t.end());
      return Median(t);
    };
    double rate;
    const double ssd = run(PlanningCost(nullptr, 1.0), "ssd", &rate, &pooled[0]);
    if (wide)
      std::printf("%-10s %9.1f (%3.0f%%)", name, ssd, 100 * rate);
    else
      std::printf("%-10s %-40s %8.1f ms (%5.1f%%)\n", name, "ssd", ssd, 100 * rate);
    nlohmann::json row = {{"task", name}, {"ssd_median_ms", ssd}, {"ssd_success", rate}};
    for (size_t k = 0; k < costs.size(); ++k) {
      const auto& c = costs[k];
      const double m = run(PlanningCost(&c.second, 1.0), c.first, &rate, &pooled[k + 1]);
      style_solves += static_cast<int>(inst.size());
      style_ok += static_cast<int>(std::lround(rate * inst.size()));
      if (wide)
        std::printf(" %15.1f (%3.0f%%, %4.2fx)", m, 100 * rate, m / ssd);
      else
        std::printf("%-10s %-40s %8.1f ms (%5.1f%%, %4.2fx)\n", name, c.first.c_str(), m,
                    100 * rate, m / ssd);
      row["costs"].push_back(
          {{"cost", c.first}, {"median_ms", m}, {"success", rate}, {"ratio_to_ssd", m / ssd}});
    }
    if (wide) std::printf("\n");
    report["planning"].push_back(row);
  }
  // Pooled over the three tasks: the median of every solve.
  const double ssd_all = Median(pooled[0]);
  if (wide) std::printf("%-10s %9.1f       ", "all", ssd_all);
  const double ssd_p90 = Quantile(pooled[0], 0.9);
  nlohmann::json row = {{"task", "all"}, {"ssd_median_ms", ssd_all}, {"ssd_p90_ms", ssd_p90}};
  for (size_t k = 0; k < costs.size(); ++k) {
    const double m = Median(pooled[k + 1]);
    if (wide)
      std::printf(" %15.1f       (%4.2fx)", m, m / ssd_all);
    else
      std::printf("%-10s %-40s %8.1f ms (%4.2fx)\n", "all", costs[k].first.c_str(), m, m / ssd_all);
    const double p90 = Quantile(pooled[k + 1], 0.9);
    row["costs"].push_back({{"cost", costs[k].first},
                            {"median_ms", m},
                            {"ratio_to_ssd", m / ssd_all},
                            {"p90_ms", p90},
                            {"p90_ratio_to_ssd", p90 / ssd_p90}});
  }
  std::printf("\n");
  std::printf("p90 over all tasks: ssd %.1f ms", ssd_p90);
  for (size_t k = 0; k < costs.size(); ++k)
    std::printf("; %s %.1f ms (%4.2fx)", costs[k].first.c_str(), Quantile(pooled[k + 1], 0.9),
                Quantile(pooled[k + 1], 0.9) / ssd_p90);
  std::printf("\n\n");
  report["planning"].push_back(row);
  report["style_solves"] = style_solves;
  report["style_success"] = style_solves ? style_ok / static_cast<double>(style_solves) : 1.0;
  report["failures"] = failures;
  std::printf("style-cost solves: %d of %d succeeded (%.2f%%)\n", style_ok, style_solves,
              style_solves ? 100.0 * style_ok / style_solves : 100.0);
  for (const auto& f : failures)
    std::printf("  failed: %s/%s %s: %s\n", f["task"].get<std::string>().c_str(),
                f["instance"].get<std::string>().c_str(), f["cost"].get<std::string>().c_str(),
                f["message"].get<std::string>().c_str());
  if (!a.json.empty()) WriteFileAtomic(a.json, report.dump(2) + "\n");
  return 0;
}

Subcommand AddBenchSim(CLI::App* app) {
  auto bsim = std::make_shared<BenchSimArgs>();
  auto* bs = app->add_subcommand(
      "bench-sim", "Benchmark execution (us per control step) and rendering/encoding (frames/s)");
  bs->add_option("--tasks", bsim->tasks, "Tasks")->delimiter(',');
  bs->add_option("--repeats", bsim->repeats, "Executions per trajectory")
      ->check(CLI::Range(1, 10000));
  bs->add_option("--render-repeats", bsim->render_repeats, "Clips per rendering case")
      ->check(CLI::Range(1, 100));
  bs->add_option("--json", bsim->json, "Write the figures to this JSON file");
  bs->add_option("--scratch", bsim->scratch, "Keep the benchmark clips in this directory");

  return {bs, [bsim] { return RunBenchSim(*bsim); }};
}

Subcommand AddBenchLearn(CLI::App* app) {
  auto bl = std::make_shared<BenchLearnArgs>();
  auto* bls = app->add_subcommand(
      "bench-learn", "Benchmark fitting style costs and planning with them against SSD alone");
  bls->add_option("-n,--count", bl->count, "Planning instances per task")
      ->check(CLI::Range(1, 10000));
  bls->add_option("--costs", bl->costs,
                  "Cost files (default: learn each of --styles, featurized and neural)")
      ->delimiter(',');
  bls->add_option("--styles", bl->styles, "Simulated raters to learn costs from")
      ->delimiter(',')
      ->check(CLI::IsMember(BuiltinStyleNames()));
  bls->add_option("--learners", bl->learners,
                  "What to learn: cost kinds, or neural:paper, neural:motion (default: every kind)")
      ->delimiter(',');
  bls->add_option("--learn-seeds", bl->learn_seeds, "Costs learned per style and kind")
      ->check(CLI::Range(1, 1000));
  bls->add_option("--labels", bl->labels, "Labels per learned cost")->check(CLI::Range(1, 10000));
  bls->add_option("--save-costs", bl->save_costs,
                  "Write the learned costs to this directory (KIND_STYLE_seedK.json)");
  bls->add_option("--nn-pairs", bl->nn_pairs, "Pairs for the neural fit")
      ->check(CLI::Range(16, 1000000));
  bls->add_option("--seed", bl->seed, "Random seed");
  bls->add_option("--json", bl->json, "Write the figures to this JSON file");

  return {bls, [bl] { return RunBenchLearn(*bl); }};
}

}  // namespace stylecost
