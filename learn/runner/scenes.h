// The run's scenes, loaded once (task file, MuJoCo model, planner, resolved instances) and
// handed to the learning jobs and the evaluation; and the motions planned on them.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "learn/runner/experiment_config.h"
#include "learn/trainer.h"
#include "sim/executor.h"
#include "tasks/task.h"

namespace stylecost {

struct RunScene {
  TaskConfig cfg;
  Task task;
  std::shared_ptr<const MujocoModel> model;
  std::shared_ptr<Planner> planner;
  std::vector<Instance> train, held_out;  // resolved with the run's seed
};

struct RunScenes {
  std::vector<RunScene> scenes;
  std::shared_ptr<const RobotModel> robot;  // the arm every scene holds
};

// Throws InputError when the tasks' scenes hold different arms.
RunScenes LoadScenes(const ExperimentConfig& c);

// The scenes as the trainer takes them (sharing models and planners).
std::vector<TrainingScene> TrainingScenes(const RunScenes& s);

// A motion the run planned and executed.
struct Motion {
  std::string task, instance, style, cost;  // style "" and cost "ssd" for the baseline
  Trajectory traj;
  SolveResult result;
  bool planned_ok = false;  // false: the plan failed and the SSD motion stands in
  TrackedMotion tracked;
  MotionTraits traits;
  std::string traj_file, tracked_file, video_file;  // relative to the run directory
  std::string Key() const { return style.empty() ? "ssd" : style + "_" + cost; }
};

// A simulated rater's score of a motion for style k (lower = more of the style).
inline double StyleScoreOf(const ExperimentConfig& c, size_t k, const MotionTraits& t) {
  return -c.styles[k].traits.Intensity(t);
}

}  // namespace stylecost
