#include "learn/training_scenes.h"

#include <algorithm>

#include "core/error.h"
#include "tasks/robot_file.h"

namespace stylecost {

std::vector<TrainingScene> LoadTrainingScenes(
    const std::vector<std::string>& tasks,
    const std::map<std::string, std::vector<std::string>>& train_instances,
    const PlannerOptions& planner, const std::string& field, const std::string& robot) {
  std::vector<TrainingScene> scenes;
  for (size_t k = 0; k < tasks.size(); ++k) {
    Task task;
    try {
      task = LoadTask(ResolveTaskPath(tasks[k]));
    } catch (const InputError& e) {
      throw InputError(field + "[" + std::to_string(k) + "]: " + e.what());
    }
    TrainingScene s;
    s.task = task.name;
    s.source = tasks[k];
    s.model = LoadScene(task.scene_path, robot);
    s.planner = std::make_shared<Planner>(s.model->world(), planner);
    const std::vector<Instance> all = ResolveInstances(task, s.model->world(), kInstanceIkSeed);
    const auto chosen = train_instances.find(task.name);
    if (chosen == train_instances.end()) {
      for (const Instance& i : all)
        if (i.split == "train") s.train.push_back(i);
    } else {
      for (const std::string& n : chosen->second) {
        auto it =
            std::find_if(all.begin(), all.end(), [&](const Instance& i) { return i.name == n; });
        if (it == all.end())
          throw InputError(task.file + ": no instance named '" + n + "' (asked for training)");
        s.train.push_back(*it);
      }
    }
    scenes.push_back(std::move(s));
  }
  return scenes;
}

}  // namespace stylecost
