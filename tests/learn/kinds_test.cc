// learn/kinds: the shipped cost kinds plan collision-free motions, and their files round-trip.
#include <catch2/catch.hpp>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/file_util.h"
#include "learn/kinds/featurized.h"
#include "learn/kinds/neural.h"
#include "learn/linear_rater.h"
#include "learn/posterior.h"
#include "learn/query_selection.h"
#include "learn/trainer.h"
#include "tasks/robot_file.h"
#include "tests/learn/learn_test_util.h"

using namespace stylecost;
using namespace stylecost::test;
namespace fs = std::filesystem;

TEST_CASE("The optimizer with each style cost returns collision-free trajectories") {
  const auto robot = Robot();
  std::vector<StyleCost> costs;
  costs.push_back(MakeFeaturizedStyleCost(
      "sad", std::make_shared<FeaturizedCost>(
                 robot, std::vector<std::string>{"radius", "height", "orientation"},
                 Eigen::Vector3d(0.97, 0.42, -0.50), 10)));
  Eigen::VectorXd wh(12);
  wh << 0.5, 0.4, -0.3, -0.2, -0.2, -0.2, -0.2, 0.2, 0.2, 0.2, 0.2, 0.2;
  costs.push_back(MakeFeaturizedStyleCost(
      "hesitant",
      std::make_shared<FeaturizedCost>(
          robot, std::vector<std::string>{"radius", "height", "orientation", "velocity"}, wh, 10)));
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(21), scale = Eigen::VectorXd::Ones(21);
  costs.push_back(FindCostKind("neural")->Make(
      "happy", std::make_shared<NeuralModel>(
                   std::make_shared<NeuralCost>(robot, Mlp({21, 42, 21, 21}, 3), mean, scale))));
  for (const char* name : {"carry", "place", "handover"}) {
    const Task task = LoadTask(ResolveTaskPath(name));
    const auto model = LoadScene(task.scene_path);
    Planner planner(model->world(), PlannerOptions{});
    const auto inst = ResolveInstances(task, model->world());
    for (const StyleCost& c : costs)
      for (size_t i = 0; i < inst.size(); i += 2) {
        Trajectory traj;
        const SolveResult r = planner.Plan(PlanningCost(&c, 1.0), inst[i].start, inst[i].goal, 10,
                                           3, inst[i].name, &traj);
        INFO(name << "/" << inst[i].name << " " << c.cost()->Describe() << ": " << r.message);
        CHECK(r.ok());
        CHECK(CheckPathWithMujoco(*model, traj.waypoints, 50).colliding_points == 0);
        CHECK(r.cost_terms.front().first == "style");
      }
  }
}
