#include "tools/commands.h"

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
#include "learn/people/human_study.h"
#include "learn/people/label_server.h"
#include "learn/people/rater_factory.h"
#include "learn/runner/manifest.h"
#include "learn/trainer.h"
#include "tasks/task.h"
#include "tools/report_script.h"

namespace fs = std::filesystem;

namespace stylecost {
namespace {

// "ssd", or a learned cost file: C_style + lambda C_ssd.
WeightedSumCost MakeCost(const std::string& name, const RobotModel& robot, double lambda = 1.0) {
  if (name == "ssd") return PlanningCost(nullptr, 1.0);
  if (fs::path(name).extension() == ".json") {
    const StyleCost style = LoadStyleCost(name, std::make_shared<RobotModel>(robot));
    return PlanningCost(&style, lambda);
  }
  throw InputError("--cost: unknown cost '" + name + "' (expected ssd or a .json cost file)");
}

void PrintHeader() {
  std::printf("%-10s %-24s %-8s %-17s %5s %8s %8s %8s %8s %8s\n", "task", "instance", "split",
              "status", "iter", "time_ms", "eval_ms", "check_ms", "cost", "clear_m");
}

void PrintRow(const std::string& task, const Instance& i, const SolveResult& r) {
  std::printf("%-10s %-24s %-8s %-17s %5d %8.1f %8.1f %8.1f %8.4f %8.4f\n", task.c_str(),
              i.name.c_str(), i.split.c_str(), ToString(r.status), r.iterations,
              1e3 * r.wall_time_s, 1e3 * r.eval_time_s, 1e3 * r.check_time_s, r.cost,
              r.check.min_clearance);
}

double Median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5))];
}

// Plans the instances of one task; writes trajectories into out (file or directory).
int PlanTask(const std::string& task_path, const std::string& only, const std::string& cost_name,
             int T_override, double duration_override, const std::string& out, uint64_t seed,
             double lambda, const PlannerOptions& popt, bool print_messages, bool header,
             std::vector<std::pair<std::string, std::string>>* written = nullptr) {
  const Task task = LoadTask(task_path);
  const auto model = MujocoModel::Load(task.scene_path);
  const CollisionWorld& world = model->world();
  const auto instances = ResolveInstances(task, world, seed);
  const int T = T_override > 0 ? T_override : task.T;
  const double duration = duration_override > 0 ? duration_override : task.duration;
  WeightedSumCost cost = MakeCost(cost_name, world.robot, lambda);
  Planner planner(world, popt);
  bool found = only.empty();
  int failures = 0;
  const bool single_file = !out.empty() && fs::path(out).extension() == ".json";
  if (single_file && only.empty() && instances.size() > 1)
    throw InputError("--out: " + out + " is a single file but the task has " +
                     std::to_string(instances.size()) +
                     " instances; give --instance or a directory");
  if (!out.empty() && !single_file) fs::create_directories(out);
  if (header) PrintHeader();
  for (const Instance& inst : instances) {
    if (!only.empty() && inst.name != only) continue;
    found = true;
    Trajectory traj;
    const SolveResult r =
        planner.Plan(cost, inst.start, inst.goal, T, duration, task.name + "/" + inst.name, &traj);
    PrintRow(task.name, inst, r);
    if (print_messages || !r.ok()) std::printf("    %s\n", r.message.c_str());
    failures += !r.ok();
    if (!out.empty()) {
      TrajectoryFile f;
      f.joint_names = world.robot.joint_names;
      f.trajectory = traj;
      f.provenance = {{"task", task.name},     {"task_file", task.file}, {"scene", task.scene_path},
                      {"instance", inst.name}, {"split", inst.split},    {"cost", cost.Describe()},
                      {"seed", seed},          {"result", ToJson(r)}};
      if (cost_name != "ssd") {
        f.provenance["cost_file"] = cost_name;
        f.provenance["lambda"] = lambda;
      }
      const std::string path =
          single_file ? out : out + "/" + task.name + "_" + inst.name + ".json";
      WriteTrajectoryFile(path, f);
      if (written && r.ok()) written->push_back({path, inst.split});
    }
  }
  if (!found) {
    std::string names;
    for (const auto& i : instances) names += (names.empty() ? "" : ", ") + i.name;
    throw InputError("--instance: task " + task.file + " has no instance '" + only +
                     "' (it has: " + names + ")");
  }
  return failures;
}

// Reads a trajectory and the model it runs on (--model, or the scene it was planned in), and
// checks that they fit.
struct Loaded {
  TrajectoryFile file;
  std::shared_ptr<const MujocoModel> model;
};
Loaded LoadTrajectoryAndModel(const std::string& path, const std::string& model_override) {
  Loaded l;
  l.file = ReadTrajectoryFile(path);
  std::string model_path = model_override;
  if (model_path.empty()) {
    const auto it = l.file.provenance.find("scene");
    if (it == l.file.provenance.end() || !it->is_string())
      throw InputError(path + ": no \"scene\" field naming the model; give --model");
    model_path = it->get<std::string>();
  }
  l.model = MujocoModel::Load(model_path);
  const auto& names = l.model->world().robot.joint_names;
  if (l.file.joint_names != names) {
    std::string want;
    for (const auto& n : names) want += (want.empty() ? "" : ", ") + n;
    throw InputError(path + ": joint_names: the trajectory has " +
                     std::to_string(l.file.joint_names.size()) + " joints; model " + model_path +
                     " expects [" + want + "]");
  }
  return l;
}

}  // namespace

int RunSimulate(const SimulateArgs& a) {
  const Loaded l = LoadTrajectoryAndModel(a.trajectory, a.model);
  const TrackedMotion m = Execute(*l.model, l.file.trajectory, a.tracking);
  std::printf("%s\n", m.report.Summary().c_str());
  std::printf("  %d steps in %.1f ms: %.2f us/step, real-time factor %.0f\n", m.report.steps,
              1e3 * m.report.wall_time_s, m.report.step_time_us, m.report.real_time_factor);
  if (!a.out.empty()) {
    nlohmann::json prov = {{"trajectory", a.trajectory}};
    for (const char* k : {"task", "instance", "cost"})
      if (l.file.provenance.contains(k)) prov[k] = l.file.provenance[k];
    WriteTrackedFile(a.out, m, prov);
    std::printf("  wrote %s\n", a.out.c_str());
  }
  return m.report.ok() ? 0 : 1;
}

int RunRender(const RenderArgs& a) {
  const Loaded l = LoadTrajectoryAndModel(a.trajectory, a.model);
  std::optional<Loaded> other;
  if (!a.other.empty()) {
    other = LoadTrajectoryAndModel(a.other, a.model.empty() ? l.model->path() : a.model);
  }
  ClipOptions clip = a.clip;
  clip.preset = ParseRenderPreset(a.preset);
  TrackingOptions track;
  track.hold_s = a.hold_s;
  std::vector<TrackedMotion> motions;
  motions.push_back(Execute(*l.model, l.file.trajectory, track));
  if (other) motions.push_back(Execute(*l.model, other->file.trajectory, track));
  std::vector<const TrackedMotion*> ptrs;
  for (const auto& m : motions) {
    ptrs.push_back(&m);
    if (!m.report.ok()) std::fprintf(stderr, "warning: %s\n", m.report.Summary().c_str());
  }
  const std::vector<std::string> labels =
      other ? std::vector<std::string>{"A", "B"} : std::vector<std::string>{""};
  const bool tty = isatty(fileno(stderr));
  if (!a.quiet)
    clip.progress = [tty](int done, int total) {
      if (tty || done == total || done % 30 == 0)
        std::fprintf(stderr, "%srendering: frame %d/%d%s", tty ? "\r" : "", done, total,
                     tty && done < total ? "" : "\n");
    };
  int frame = a.frame;
  const bool png = fs::path(a.out).extension() == ".png";
  if (png && frame < 0) frame = static_cast<int>(l.file.trajectory.duration * clip.fps / 2);
  const ClipStats s = RenderClip(*l.model, ptrs, labels, a.out, clip, png ? frame : -1);
  std::printf(
      "wrote %s: %d frame%s %dx%d, %s preset, %.2f s (%.0f frames/s; render %.2f s, "
      "encode %.2f s on the other core) on %s\n",
      a.out.c_str(), s.frames, s.frames == 1 ? "" : "s", s.width, s.height, a.preset.c_str(),
      s.wall_s, s.fps(), s.render_s, s.encode_s, s.gl_renderer.c_str());
  return 0;
}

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
    const auto model = MujocoModel::Load(task.scene_path);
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
  fs::create_directories(dir);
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

int RunTrain(const TrainArgs& a) {
  TrainOptions o = a.options;
  const auto cost_kind = CostKindFromString(a.cost == "nn" ? "neural" : a.cost);
  if (!cost_kind)
    throw InputError("--cost: expected featurized or neural (nn), got '" + a.cost + "'");
  o.kind = *cost_kind;
  if (o.label_log.empty() && !a.out.empty()) o.label_log = a.out + ".labels.jsonl";
  if (!o.label_log.empty() && fs::exists(o.label_log))
    throw InputError(o.label_log + ": the label log exists; move it away or give --label-log");
  if (a.out.empty()) throw InputError("-o: give the output cost file (.json)");
  RaterConfig rc;
  const auto kind = RaterKindFromString(a.rater);
  if (!kind || *kind == RaterKind::kHuman)
    throw InputError("--rater: expected simulated or external, got '" + a.rater +
                     "' (people label in an experiment run: stylecost label)");
  rc.kind = *kind;
  rc.beta = a.beta;
  rc.lapse = a.lapse;
  rc.command = a.command;
  RaterSetup rs;
  rs.style = o.style;
  rs.seed = o.seed;
  if (rc.kind == RaterKind::kSimulated) rs.traits = BuiltinTraitWeights(o.style);
  const std::vector<TrainingScene> scenes = LoadTrainingScenes(a.tasks, {}, a.planner, o.seed);
  std::unique_ptr<Rater> rater = MakeRater(rc, rs, "--rater");
  std::printf("training a %s cost for '%s': %d labels in batches of %d, rater: %s\n",
              ToString(o.kind), o.style.c_str(), o.labels, o.batch, rater->Describe().c_str());
  const TrainResult r = TrainStyleCost(o, scenes, rater.get(), [&](const BatchLog& b) {
    std::printf(
        "  batch %2d: %3d/%d labels  %-9s %-26s plan %7.1f ms (%s)  execute %6.1f ms  "
        "fit %s\n",
        b.batch, b.labels, o.labels, b.task.c_str(), b.instance.c_str(), b.plan_ms,
        b.plan_status.c_str(), b.execute_ms, b.fit.Describe().c_str());
    std::fflush(stdout);
  });
  SaveStyleCost(a.out, r.cost, scenes.front().model->world().robot.joint_names);
  if (r.cost.featurized) {
    const auto labels = r.cost.featurized->WeightLabels();
    std::printf("w_%s:", o.style.c_str());
    for (size_t i = 0; i < labels.size(); ++i)
      std::printf(" %s %.3g%s", labels[i].c_str(), r.cost.featurized->weights()[i],
                  i + 1 < labels.size() ? "," : "");
    std::printf("\n");
  }
  std::printf("wrote %s (%zu labels, %.1f s); labels in %s\n", a.out.c_str(), r.pairs.size(),
              r.seconds, o.label_log.c_str());
  return 0;
}

int RunBenchLearn(const BenchLearnArgs& a) {
  nlohmann::json report = {{"benchmark", "learn"}, {"seed", a.seed}};
  const Task carry = LoadTask(ResolveTaskPath("carry"));
  const auto carry_model = MujocoModel::Load(carry.scene_path);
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
    const auto scenes =
        LoadTrainingScenes({"carry", "place", "handover"}, {}, PlannerOptions{}, a.seed);
    for (const CostKind kind : EnumValues(CostKind{})) {
      TrainOptions o;
      o.style = "sad";
      o.kind = kind;
      o.labels = 16;
      o.seed = a.seed;
      SimulatedRater rater("sad", 5, 0.05, a.seed);
      std::fprintf(stderr, "training a %s sad cost (16 simulated labels)...\n", ToString(kind));
      costs.push_back({std::string(ToString(kind)) + " sad (16 labels)",
                       TrainStyleCost(o, scenes, &rater).cost});
    }
  } else {
    for (const auto& f : a.costs) costs.push_back({f, LoadStyleCost(f, robot)});
  }
  std::printf("\nPlanning at T = 10, %d random instances per task (median ms, success)\n", a.count);
  std::printf("%-10s %16s", "task", "ssd");
  for (const auto& c : costs) std::printf(" %30s", c.first.c_str());
  std::printf("\n");
  std::vector<std::vector<double>> pooled(costs.size() + 1);  // solve times over all tasks
  for (const char* name : {"carry", "place", "handover"}) {
    const Task task = LoadTask(ResolveTaskPath(name));
    const auto model = MujocoModel::Load(task.scene_path);
    const auto inst = GenerateInstances(task, model->world(), a.count, a.seed);
    Planner planner(model->world(), PlannerOptions{});
    auto run = [&](const WeightedSumCost& cost, double* rate, std::vector<double>* all) {
      std::vector<double> t;
      int ok = 0;
      for (const Instance& i : inst) {
        const SolveResult r =
            planner.Plan(cost, i.start, i.goal, 10, task.duration, i.name, nullptr);
        t.push_back(1e3 * r.wall_time_s);
        ok += r.ok();
      }
      *rate = ok / static_cast<double>(inst.size());
      all->insert(all->end(), t.begin(), t.end());
      return Median(t);
    };
    double rate;
    const double ssd = run(PlanningCost(nullptr, 1.0), &rate, &pooled[0]);
    std::printf("%-10s %9.1f (%3.0f%%)", name, ssd, 100 * rate);
    nlohmann::json row = {{"task", name}, {"ssd_median_ms", ssd}, {"ssd_success", rate}};
    for (size_t k = 0; k < costs.size(); ++k) {
      const auto& c = costs[k];
      const double m = run(PlanningCost(&c.second, 1.0), &rate, &pooled[k + 1]);
      std::printf(" %15.1f (%3.0f%%, %4.2fx)", m, 100 * rate, m / ssd);
      row["costs"].push_back(
          {{"cost", c.first}, {"median_ms", m}, {"success", rate}, {"ratio_to_ssd", m / ssd}});
    }
    std::printf("\n");
    report["planning"].push_back(row);
  }
  // Pooled over the three tasks: the median of every solve.
  const double ssd_all = Median(pooled[0]);
  std::printf("%-10s %9.1f       ", "all", ssd_all);
  nlohmann::json row = {{"task", "all"}, {"ssd_median_ms", ssd_all}};
  for (size_t k = 0; k < costs.size(); ++k) {
    const double m = Median(pooled[k + 1]);
    std::printf(" %15.1f       (%4.2fx)", m, m / ssd_all);
    row["costs"].push_back(
        {{"cost", costs[k].first}, {"median_ms", m}, {"ratio_to_ssd", m / ssd_all}});
  }
  std::printf("\n");
  report["planning"].push_back(row);
  if (!a.json.empty()) WriteFileAtomic(a.json, report.dump(2) + "\n");
  return 0;
}

int RunPlan(const PlanArgs& a) {
  return PlanTask(ResolveTaskPath(a.task), a.instance, a.cost, a.T, a.duration, a.out, a.seed,
                  a.lambda, a.planner, !a.quiet, true);
}

int RunDemo(const DemoArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  int failures = 0;
  bool header = true;
  std::vector<std::pair<std::string, std::string>> written;  // trajectory file, split
  for (const char* t : {"carry", "place", "handover"}) {
    failures += PlanTask(ResolveTaskPath(t), "", "ssd", 0, 0, a.out, 1, 1.0, a.planner, false,
                         header, &written);
    header = false;
  }
  // Execute every planned trajectory in MuJoCo; render the held-out ones (what a study shows).
  std::printf("\nExecution in MuJoCo (PD tracking; the goal held 0.5 s)\n");
  std::printf("%-44s %10s %10s %10s %9s %9s %s\n", "trajectory", "rms_rad", "max_rad", "ee_mm",
              "contacts", "RTF", "video");
  fs::create_directories(a.out + "/tracked");
  if (a.video != "none") fs::create_directories(a.out + "/videos");
  std::map<std::string, std::shared_ptr<const MujocoModel>> models;
  TrackingOptions track;
  track.hold_s = 0.5;
  int bad_tracking = 0;
  for (const auto& [path, split] : written) {
    const TrajectoryFile f = ReadTrajectoryFile(path);
    const std::string scene = f.provenance["scene"].get<std::string>();
    if (!models.count(scene)) models[scene] = MujocoModel::Load(scene);
    const MujocoModel& model = *models[scene];
    const TrackedMotion m = Execute(model, f.trajectory, track);
    const std::string stem = fs::path(path).stem().string();
    WriteTrackedFile(a.out + "/tracked/" + stem + ".json", m, {{"trajectory", path}});
    bad_tracking += !m.report.ok();
    std::string video = "-";
    if (a.video == "all" || (a.video == "held_out" && split == "held_out")) {
      video = a.out + "/videos/" + stem + ".mp4";
      ClipOptions clip;
      clip.overlay_path = true;
      RenderClip(model, {&m}, {""}, video, clip);
    }
    std::printf("%-44s %10.2e %10.2e %10.3f %9zu %9.0f %s\n", stem.c_str(),
                m.report.rms_joint_error, m.report.max_joint_error, 1e3 * m.report.max_ee_error,
                m.report.contacts.size(), m.report.real_time_factor, video.c_str());
    if (!m.report.ok()) std::printf("    %s\n", m.report.Summary().c_str());
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "\n%d plans failed, %d executions had problems; trajectories in %s/, tracked "
      "motions in %s/tracked/%s (%.2f s in all)\n",
      failures, bad_tracking, a.out.c_str(), a.out.c_str(),
      a.video == "none" ? "" : (", videos in " + a.out + "/videos/").c_str(), s);
  return failures + bad_tracking;
}

int RunBench(const BenchArgs& a) {
  nlohmann::json report = {{"benchmark", "plan"},
                           {"seed", a.seed},
                           {"count", a.count},
                           {"cost", a.cost},
                           {"lambda", a.lambda},
                           {"margin_m", a.planner.path.margin},
                           {"samples_per_segment", a.planner.path.samples_per_segment},
                           {"results", nlohmann::json::array()}};
  std::printf("%-10s %4s %6s %9s %9s %9s %9s %8s %8s %8s %8s %7s\n", "task", "T", "n", "success",
              "median_ms", "p90_ms", "max_ms", "med_iter", "eval_ms", "check_ms", "fcl_k", "gen_s");
  std::map<int, std::vector<double>> pooled;  // solve times over all tasks, by T
  std::map<int, int> pooled_ok;
  for (const std::string& name : a.tasks) {
    const Task task = LoadTask(ResolveTaskPath(name));
    const auto model = MujocoModel::Load(task.scene_path);
    const auto g0 = std::chrono::steady_clock::now();
    const auto instances = GenerateInstances(task, model->world(), a.count, a.seed);
    const double gen_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - g0).count();
    WeightedSumCost cost = MakeCost(a.cost, model->world().robot, a.lambda);
    Planner planner(model->world(), a.planner);
    for (int T : a.T) {
      std::vector<double> times, iters, evals, checks, queries;  // ms; eval: costs, constraints
      int ok = 0;
      std::map<std::string, int> statuses;
      for (size_t i = 0; i < instances.size(); ++i) {
        const SolveResult r =
            planner.Plan(cost, instances[i].start, instances[i].goal, T, task.duration,
                         task.name + "/" + instances[i].name, nullptr);
        times.push_back(1e3 * r.wall_time_s);
        iters.push_back(r.iterations);
        evals.push_back(1e3 * r.eval_time_s);
        checks.push_back(1e3 * r.check_time_s);
        queries.push_back(static_cast<double>(r.fcl_queries));
        pooled[T].push_back(1e3 * r.wall_time_s);
        pooled_ok[T] += r.ok();
        ok += r.ok();
        statuses[ToString(r.status)]++;
        std::fprintf(stderr, "\r%s T=%d: %zu/%zu", name.c_str(), T, i + 1, instances.size());
      }
      std::fprintf(stderr, "\r%*s\r", 40, "");
      const double rate = ok / static_cast<double>(instances.size());
      std::printf("%-10s %4d %6zu %8.1f%% %9.2f %9.2f %9.2f %8.0f %8.2f %8.2f %8.2f %7.2f\n",
                  name.c_str(), T, instances.size(), 100 * rate, Median(times),
                  Quantile(times, 0.9), *std::max_element(times.begin(), times.end()),
                  Median(iters), Median(evals), Median(checks), 1e-3 * Median(queries), gen_s);
      report["results"].push_back({{"task", name},
                                   {"T", T},
                                   {"n", instances.size()},
                                   {"success_rate", rate},
                                   {"median_ms", Median(times)},
                                   {"p90_ms", Quantile(times, 0.9)},
                                   {"max_ms", *std::max_element(times.begin(), times.end())},
                                   {"median_iterations", Median(iters)},
                                   {"median_eval_ms", Median(evals)},
                                   {"median_check_ms", Median(checks)},
                                   {"median_fcl_queries", Median(queries)},
                                   {"statuses", statuses},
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

int RunExperimentCommand(const RunArgs& a) {
  const ExperimentConfig c = LoadExperiment(a.file);
  if (a.check_only) {
    std::printf("%s: valid (%zu styles, %zu costs, %zu tasks)\n", a.file.c_str(), c.styles.size(),
                c.costs.size(), c.tasks.size());
    return 0;
  }
  RunOptions ro = a.options;
  if (!a.video.empty()) {
    ro.video = VideoModeFromString(a.video);
    if (!ro.video) throw InputError("--video: expected off, fast or study, got '" + a.video + "'");
  }
  const RunSummary s = RunExperiment(c, ro);
  if (c.output.plots || c.output.report) {  // plots and report.html: tools/report.py (matplotlib)
    std::string out;
    const auto files = RunReportScript(s.out_dir, c.output.plots, c.output.report, &out);
    if (files)
      AddToManifest(s.out_dir, *files);
    else
      std::fprintf(stderr, "warning: plots and report failed (tools/report.py): %s\n", out.c_str());
  }
  std::printf(
      "experiment %s: done in %.1f s; %d labels asked, %d taken from earlier label logs; "
      "%d plans, %d failed\n",
      c.name.c_str(), s.seconds, s.labels_asked, s.labels_replayed, s.plans, s.plans_failed);
  for (const auto& w : s.warnings) std::printf("  warning: %s\n", w.c_str());
  std::printf("report: %s/report.html  metrics: %s/metrics.json\n", s.out_dir.c_str(),
              s.out_dir.c_str());
  return s.plans_failed == 0 ? 0 : 1;
}

int RunStudyCommand(const StudyArgs& a) {
  const StudyDesign d = LoadStudyDesign(a.run_dir);
  if (a.export_only) {
    const ExportSummary e = ExportStudies(d, PeopleDbPath(a.run_dir));
    std::printf(
        "%s: %d study 1 and %d study 2 participants finished (%d unfinished, in "
        "human/participants.csv only)\n",
        a.run_dir.c_str(), e.study1_finished, e.study2_finished, e.unfinished);
    for (const auto& f : e.files) std::printf("  wrote %s/%s\n", a.run_dir.c_str(), f.c_str());
    AddHumanStats(a.run_dir);
    std::string out;
    const auto files = RunReportScript(a.run_dir, true, true, &out);
    if (!files) {
      std::fprintf(stderr, "error: tools/report.py failed:\n%s\n", out.c_str());
      return 3;
    }
    std::vector<std::string> all = e.files;
    all.insert(all.end(), files->begin(), files->end());
    AddToManifest(a.run_dir, all);
    std::printf("report: %s/report.html (with the human results)\n", a.run_dir.c_str());
    return 0;
  }
  ServerOptions so = a.server;
  so.run_dir = a.run_dir;
  so.label = false;
  so.study = true;
  WebServer ws(so);
  ws.Bind();
  std::fprintf(stderr,
               "study pages (%zu motions, %zu styles): Study 1: %s  Study 2: %s\n"
               "answers go to %s; stop with Ctrl-C, then run stylecost study %s --export\n",
               d.motions.size(), d.styles.size(), ws.Url("/study?s=1").c_str(),
               ws.Url("/study?s=2").c_str(), PeopleDbPath(a.run_dir).c_str(), a.run_dir.c_str());
  ws.Serve();
  return 0;
}

}  // namespace stylecost
