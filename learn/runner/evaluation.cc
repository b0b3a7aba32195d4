#include "learn/runner/evaluation.h"

#include <chrono>
#include <memory>

#include "core/trajectory_io.h"
#include "sim/video.h"

namespace stylecost {
namespace {

using nlohmann::json;

// Plans one learned cost on an instance; a failed plan takes the SSD motion.
Motion PlanLearned(const ExperimentConfig& c, const RunScene& s, const Instance& inst,
                   const std::string& style, const std::string& cost, const StyleCost& sc,
                   const Motion& ssd, Evaluation* ev, const Progress& progress) {
  Motion m;
  m.task = s.task.name;
  m.instance = inst.name;
  m.style = style;
  m.cost = cost;
  const auto tp = std::chrono::steady_clock::now();
  m.result = s.planner->Plan(PlanningCost(&sc, c.train.lambda), inst.start, inst.goal, c.train.T,
                             c.train.duration, m.task + "/" + m.instance + " " + m.Key(), &m.traj);
  ev->timing["plans_ms"][m.task + "/" + m.instance + "/" + m.Key()] = 1e3 * Since(tp);
  m.planned_ok = m.result.ok();
  ++ev->plans;
  if (!m.planned_ok) {
    ++ev->plans_failed;
    ev->warnings.push_back(m.task + "/" + m.instance + " " + m.Key() + ": " +
                           ToString(m.result.status) +
                           "; the SSD motion stands in for it in the studies");
    progress("warning: %s", ev->warnings.back().c_str());
    m.traj = ssd.traj;
    m.tracked = ssd.tracked;
  } else {
    m.tracked = Execute(*s.model, m.traj);
  }
  m.traits = Traits(m.tracked);
  return m;
}

// Writes a motion's trajectory, tracked states and video (as the configuration asks).
void WriteMotion(const ExperimentConfig& c, VideoMode video, const RunScene& s,
                 const RobotModel& robot, std::unique_ptr<Renderer>* renderer, Motion* m,
                 RunDir* run, double* render_s) {
  const std::string base = m->task + "/" + m->instance + "/" + m->Key();
  if (c.output.trajectories) {
    TrajectoryFile f;
    f.joint_names = robot.joint_names;
    f.trajectory = m->traj;
    m->traj_file = "trajectories/" + base + ".json";
    f.provenance = {{"task", m->task},
                    {"task_file", s.task.file},
                    {"scene", SceneReference(s.task.scene_path, run->Path(m->traj_file))},
                    {"instance", m->instance},
                    {"split", "held_out"},
                    {"style", m->style.empty() ? json(nullptr) : json(m->style)},
                    {"cost", m->cost},
                    {"lambda", c.train.lambda},
                    {"planned_ok", m->planned_ok},
                    {"result", ToJson(m->result)}};
    run->MakeDir("trajectories/" + m->task + "/" + m->instance);
    WriteTrajectoryFile(run->Path(m->traj_file), f);
    run->Wrote(m->traj_file);
  }
  if (c.output.tracked) {
    m->tracked_file = "tracked/" + base + ".json";
    run->MakeDir("tracked/" + m->task + "/" + m->instance);
    WriteTrackedFile(run->Path(m->tracked_file), m->tracked,
                     {{"task", m->task}, {"instance", m->instance}, {"cost", m->Key()}});
    run->Wrote(m->tracked_file);
  }
  if (video != VideoMode::kOff) {
    const auto tr = std::chrono::steady_clock::now();
    const RenderPreset preset =
        video == VideoMode::kStudy ? RenderPreset::kStudy : RenderPreset::kFast;
    if (!*renderer) *renderer = std::make_unique<Renderer>(*s.model, 640, 480, 1, preset, "front");
    m->video_file = "videos/" + base + ".mp4";
    run->MakeDir("videos/" + m->task + "/" + m->instance);
    ClipOptions co;
    co.preset = preset;
    RenderClip(renderer->get(), {&m->tracked}, {""}, run->Path(m->video_file), co);
    run->Wrote(m->video_file);
    *render_s += Since(tr);
  }
}

}  // namespace

Evaluation EvaluateHeldOut(const ExperimentConfig& c, VideoMode video, const RunScenes& scenes,
                           const HeldOutPool& pool, const std::map<std::string, StyleCost>& costs,
                           RunDir* run, const Progress& progress) {
  const auto t = std::chrono::steady_clock::now();
  Evaluation ev;
  size_t k_ssd = 0;
  double render_s = 0;
  for (const RunScene& s : scenes.scenes) {
    std::unique_ptr<Renderer> renderer;
    for (const Instance& inst : s.held_out) {
      const Motion& ssd = pool.ssd[k_ssd++];
      std::vector<Motion> here{ssd};
      for (const StyleConfig& st : c.styles)
        for (const std::string& cost : c.LearnedCosts())
          here.push_back(PlanLearned(c, s, inst, st.name, cost, costs.at(st.name + "_" + cost), ssd,
                                     &ev, progress));
      for (Motion& m : here) WriteMotion(c, video, s, *scenes.robot, &renderer, &m, run, &render_s);
      progress("evaluated %s/%s: %zu motions", s.task.name.c_str(), inst.name.c_str(), here.size());
      for (Motion& m : here) ev.motions.push_back(std::move(m));
    }
  }
  ev.timing["evaluation_s"] = Since(t);
  ev.timing["render_s"] = render_s;
  return ev;
}

}  // namespace stylecost
