#include "tools/cli/commands.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <random>

#include "core/dir_lock.h"
#include "core/error.h"
#include "core/file_util.h"
#include "core/trajectory_io.h"
#include "learn/people/human_study.h"
#include "learn/people/label_server.h"
#include "learn/people/rater_factory.h"
#include "learn/runner/manifest.h"
#include "learn/runner/online_config.h"
#include "learn/trainer.h"
#include "tasks/robot_file.h"
#include "tasks/task.h"
#include "tasks/yaml_util.h"
#include "tools/cli/command_util.h"
#include "tools/cli/report_script.h"

namespace fs = std::filesystem;

namespace stylecost {
namespace {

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

// Plans the instances of one task; writes trajectories into out (file or directory).
int PlanTask(const std::string& task_path, const std::string& only,
             const std::vector<std::string>& cost_specs, int T_override, double duration_override,
             const std::string& out, uint64_t seed, double lambda, const PlannerOptions& popt,
             bool print_messages, bool header, const std::string& robot,
             std::vector<std::pair<std::string, std::string>>* written = nullptr) {
  const Task task = LoadTask(task_path);
  const auto model = LoadScene(task.scene_path, robot);
  const CollisionWorld& world = model->world();
  const auto instances = ResolveInstances(task, world, seed);
  const int T = T_override > 0 ? T_override : task.T;
  const double duration = duration_override > 0 ? duration_override : task.duration;
  const CostBlend blend = MakeCostBlend(cost_specs, world.robot, lambda, T);
  const WeightedSumCost& cost = blend.cost;
  Planner planner(world, popt);
  bool found = only.empty();
  int failures = 0;
  const bool single_file = !out.empty() && fs::path(out).extension() == ".json";
  if (single_file && only.empty() && instances.size() > 1)
    throw InputError("--out: " + out + " is a single file but the task has " +
                     std::to_string(instances.size()) +
                     " instances; give --instance or a directory");
  if (!out.empty() && !single_file) MakeDirectories(out);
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
      const std::string path =
          single_file ? out : out + "/" + task.name + "_" + inst.name + ".json";
      const TrajectoryFile f =
          PlannedFile(task, *model, inst, cost, blend.files, blend.lambda, seed, r, traj, path);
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
Loaded LoadTrajectoryAndModel(const std::string& path, const std::string& model_override,
                              const std::string& robot_override) {
  Loaded l;
  l.file = ReadTrajectoryFile(path);
  // The robot: --robot, else the file's (relative to it), else the default.
  std::string robot = robot_override;
  if (robot.empty()) {
    const auto it = l.file.provenance.find("robot");
    if (it != l.file.provenance.end() && it->is_string() && !it->get<std::string>().empty()) {
      try {
        robot = ResolveRobotPath(it->get<std::string>(), path);
      } catch (const InputError& e) {
        throw InputError(path + ": robot: " + e.what() + " (give --robot to use another)");
      }
    }
  }
  std::string model_path = model_override;
  if (model_path.empty()) {
    const auto it = l.file.provenance.find("scene");
    if (it == l.file.provenance.end() || !it->is_string())
      throw InputError(path + ": no \"scene\" field naming the model; give --model");
    model_path = ResolveSceneReference(it->get<std::string>(), path);
  }
  try {
    l.model = LoadScene(model_path, robot);
  } catch (const InputError& e) {
    throw InputError(model_override.empty()
                         ? path + ": scene: " + e.what() + " (give --model to use another scene)"
                         : std::string("--model: ") + e.what());
  }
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
  const Loaded l = LoadTrajectoryAndModel(a.trajectory, a.model, a.robot);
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
  const Loaded l = LoadTrajectoryAndModel(a.trajectory, a.model, a.robot);
  std::optional<Loaded> other;
  if (!a.other.empty()) {
    other = LoadTrajectoryAndModel(a.other, a.model.empty() ? l.model->path() : a.model,
                                   a.robot.empty() ? l.model->robot_spec().file : a.robot);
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

int RunPlan(const PlanArgs& a) {
  return PlanTask(ResolveTaskPath(a.task), a.instance, a.costs, a.T, a.duration, a.out, a.seed,
                  a.lambda, a.planner, !a.quiet, true, a.robot);
}

int RunDemo(const DemoArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  int failures = 0;
  bool header = true;
  std::vector<std::pair<std::string, std::string>> written;  // trajectory file, split
  for (const char* t : {"carry", "place", "handover"}) {
    failures += PlanTask(ResolveTaskPath(t), "", {"ssd"}, 0, 0, a.out, 1, 1.0, a.planner, false,
                         header, a.robot, &written);
    header = false;
  }
  // Execute every planned trajectory in MuJoCo; render the held-out ones (what a study shows).
  std::printf("\nExecution in MuJoCo (PD tracking; the goal held 0.5 s)\n");
  std::printf("%-44s %10s %10s %10s %9s %9s %s\n", "trajectory", "rms_rad", "max_rad", "ee_mm",
              "contacts", "RTF", "video");
  MakeDirectories(a.out + "/tracked");
  if (a.video != "none") MakeDirectories(a.out + "/videos");
  std::map<std::string, std::shared_ptr<const MujocoModel>> models;
  TrackingOptions track;
  track.hold_s = 0.5;
  int bad_tracking = 0;
  for (const auto& [path, split] : written) {
    const TrajectoryFile f = ReadTrajectoryFile(path);
    const std::string scene = ResolveSceneReference(f.provenance["scene"].get<std::string>(), path);
    if (!models.count(scene)) models[scene] = LoadScene(scene, a.robot);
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

int RunExperimentCommand(const RunArgs& a) {
  ExperimentConfig c;
  if (a.robot.empty()) {
    c = LoadExperiment(a.file);
  } else {
    // As if the file said robot: ROBOT (a path is the caller's, so made absolute here).
    const YamlReader r(a.file);
    YAML::Node root = YAML::Clone(r.root());
    const bool path =
        a.robot.find('/') != std::string::npos || fs::path(a.robot).extension() == ".yaml";
    root["robot"] = path ? fs::absolute(a.robot).lexically_normal().string() : a.robot;
    c = LoadExperiment(YamlReader(a.file, root));
  }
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
  if (c.output.plots ||
      c.output.report) {  // plots and report.html: tools/cli/report.py (matplotlib)
    std::string out;
    const auto files = RunReportScript(s.out_dir, c.output.plots, c.output.report, &out);
    if (files)
      AddToManifest(s.out_dir, *files);
    else
      std::fprintf(stderr, "warning: plots and report failed (tools/cli/report.py): %s\n",
                   out.c_str());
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
  // The study server and the export write into the run (people.sqlite, human/, the report):
  // no run --fresh may delete it meanwhile, and one export at a time. The run is read once the
  // lock is held (a run that holds it is named, not its half-written manifest).
  const auto lock = DirLock::AcquireChecked(
      a.run_dir, a.export_only ? "stylecost study --export" : "the stylecost study server", [&] {
        if (!IsDirectory(a.run_dir) || !PathExists(a.run_dir + "/manifest.json"))
          throw InputError(a.run_dir + ": not a stylecost run directory (no manifest.json)");
      });
  const StudyDesign d = LoadStudyDesign(a.run_dir);
  const OnlineStudyConfig online = a.online.empty()
                                       ? OnlineStudyOfRun(a.run_dir, d.styles, d.learned_costs)
                                       : LoadOnlineStudyFile(a.online, d.styles, d.learned_costs);
  if (a.export_only) {
    const ExportSummary e = ExportStudies(d, PeopleDbPath(a.run_dir), online);
    std::printf(
        "%s: %d study 1 and %d study 2 participants finished (%d unfinished, in "
        "human/participants.csv only; %d excluded by the catch trials)\n",
        a.run_dir.c_str(), e.study1_finished, e.study2_finished, e.unfinished, e.excluded);
    for (const auto& f : e.files) std::printf("  wrote %s/%s\n", a.run_dir.c_str(), f.c_str());
    AddHumanStats(a.run_dir, e.crowd);
    std::string out;
    const auto files = RunReportScript(a.run_dir, true, true, &out);
    if (!files) {
      std::fprintf(stderr, "error: tools/cli/report.py failed:\n%s\n", out.c_str());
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
  so.online = online;
  WebServer ws(so);
  ws.Bind();
  std::fprintf(stderr,
               "study pages (%zu motions, %zu styles): Study 1: %s  Study 2: %s\n"
               "answers go to %s; stop with Ctrl-C, then run stylecost study %s --export\n",
               d.motions.size(), d.styles.size(), ws.Url("/study?s=1").c_str(),
               ws.Url("/study?s=2").c_str(), PeopleDbPath(a.run_dir).c_str(), a.run_dir.c_str());
  if (!online.id_params.empty()) {
    std::string link = ws.ParticipantUrl("/study?s=1");
    for (const std::string& p : online.id_params)
      link += (link.find('?') == std::string::npos ? "?" : "&") + p + "={{%" + p + "%}}";
    std::fprintf(stderr, "entry link (%s; the platform fills the ids in): %s\n",
                 online.platform.c_str(), link.c_str());
  }
  if (!so.public_url.empty())
    std::fprintf(stderr, "public: participants open %s (no token); the operator's dashboard: %s\n",
                 ws.ParticipantUrl("/study?s=1").c_str(), ws.Url("/dashboard").c_str());
  else
    std::fprintf(stderr, "dashboard: %s\n", ws.Url("/dashboard").c_str());
  ws.Serve();
  return 0;
}

}  // namespace stylecost
