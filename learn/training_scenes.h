// The scenes the learning loop trains on: each task's model, a planner on it and its training
// instances, loaded once by the caller (the runner's scenes, or LoadTrainingScenes for the CLI,
// Python and the benchmarks).
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/planning/optimizer.h"
#include "sim/mujoco_model.h"
#include "tasks/task.h"

namespace stylecost {

struct TrainingScene {
  std::string task;    // the task's name (file stem)
  std::string source;  // what the caller named it by (a shipped name or a task-file path)
  std::shared_ptr<const MujocoModel> model;
  std::shared_ptr<Planner> planner;
  std::vector<Instance> train;
};

// Loads task files (shipped names or paths) and resolves their instances (IK seeded by
// kInstanceIkSeed, whatever the caller's seed);
// train_instances (by task name) picks instances, else each file's train split. Throws
// InputError naming `field` for an unknown task or instance.
std::vector<TrainingScene> LoadTrainingScenes(
    const std::vector<std::string>& tasks,
    const std::map<std::string, std::vector<std::string>>& train_instances,
    const PlannerOptions& planner, const std::string& field = "--tasks",
    const std::string& robot = "");  // a shipped robot or a robot file; empty: the default

}  // namespace stylecost
