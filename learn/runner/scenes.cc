#include "learn/runner/scenes.h"

#include "core/error.h"
#include "tasks/robot_file.h"

namespace stylecost {
namespace {

std::vector<Instance> Pick(const std::vector<Instance>& all,
                           const std::vector<std::string>& names) {
  std::vector<Instance> out;
  for (const std::string& n : names)
    for (const Instance& i : all)
      if (i.name == n) out.push_back(i);
  return out;
}

}  // namespace

RunScenes LoadScenes(const ExperimentConfig& c) {
  RunScenes out;
  for (const TaskConfig& tc : c.tasks) {
    RunScene s;
    s.cfg = tc;
    s.task = LoadTask(tc.task);
    s.model = LoadScene(s.task.scene_path, ResolveRobotPath(c.robot, c.file));
    s.planner = std::make_shared<Planner>(s.model->world(), c.planner);
    const std::vector<Instance> all = ResolveInstances(s.task, s.model->world(), kInstanceIkSeed);
    s.train = Pick(all, tc.train);
    s.held_out = Pick(all, tc.held_out);
    if (!out.robot) out.robot = std::make_shared<RobotModel>(s.model->world().robot);
    if (s.model->world().robot.joint_names != out.robot->joint_names)
      throw InputError(c.file + ": tasks: the scenes of the tasks hold different arms");
    out.scenes.push_back(std::move(s));
  }
  return out;
}

std::vector<TrainingScene> TrainingScenes(const RunScenes& s) {
  std::vector<TrainingScene> out;
  for (const RunScene& r : s.scenes)
    out.push_back({r.task.name, r.cfg.task, r.model, r.planner, r.train});
  return out;
}

}  // namespace stylecost
