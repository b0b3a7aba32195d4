// Shared helpers of learn's tests: the carry scene's arm, SSD's plan that variations perturb,
// random smooth motions and Bradley-Terry labels of a known cost.
#pragma once

#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <memory>
#include <random>
#include <vector>

#include "core/kinematics.h"
#include "learn/preferences.h"
#include "learn/queries.h"
#include "learn/query_pool.h"
#include "tasks/robot_file.h"
#include "tests/test_util.h"

namespace stylecost::test {

inline std::shared_ptr<const MujocoModel> Model() {
  static const auto m = LoadScene(test::ScenePath("carry"));
  return m;
}
inline std::shared_ptr<const RobotModel> Robot() {
  return std::make_shared<RobotModel>(Model()->world().robot);
}

// SSD's plan (T = 10, 3 s) of carry's first instance: the x0 that variations perturb.
inline Trajectory CarrySsdPlan(const MujocoModel& model, Planner* planner) {
  const Task task = LoadTask(ResolveTaskPath("carry"));
  const auto inst = ResolveInstances(task, model.world());
  Trajectory x0;
  REQUIRE(
      planner->Plan(PlanningCost(nullptr, 1), inst[0].start, inst[0].goal, 10, 3, "x0", &x0).ok());
  return x0;
}

// Random smooth trajectories near home: states by forward kinematics.
inline WaypointStates RandomStates(const RobotModel& r, int T, std::mt19937_64* rng) {
  std::normal_distribution<double> n(0, 0.5);
  Eigen::VectorXd a(r.dof()), b(r.dof());
  for (int j = 0; j < r.dof(); ++j) {
    a[j] = r.home[j] + n(*rng);
    b[j] = r.home[j] + n(*rng);
  }
  Eigen::MatrixXd x = StraightLine(a, b, T) + SmoothPerturbation(r.dof(), T, 0.8, rng);
  return KinematicStates(r, x);
}

// Labels drawn from a Bradley-Terry model of `cost` (lower preferred) with temperature beta.
inline std::vector<LabeledPair> DrawPairs(const std::function<double(const WaypointStates&)>& cost,
                                          double beta, int n, const RobotModel& r,
                                          std::mt19937_64* rng) {
  std::vector<LabeledPair> out;
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < n; ++i) {
    LabeledPair p;
    p.a = RandomStates(r, 10, rng);
    p.b = RandomStates(r, 10, rng);
    const double pa = 1 / (1 + std::exp(-beta * (cost(p.b) - cost(p.a))));
    p.choice = u(*rng) < pa ? Choice::kA : Choice::kB;
    out.push_back(p);
  }
  return out;
}

}  // namespace stylecost::test
