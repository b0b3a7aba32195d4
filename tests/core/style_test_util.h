// Shared helpers of the style-cost tests: the carry scene's arm and random trajectories near home.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <random>

#include "core/kinematics.h"
#include "tests/core/core_test_util.h"

namespace stylecost::test {

inline std::shared_ptr<const RobotModel> Robot() {
  static const auto model = World("carry");
  return std::make_shared<RobotModel>(model->world().robot);
}

// A random trajectory near home (away from the pointing-straight-up singularity of acos).
inline Eigen::MatrixXd RandomTrajectory(const RobotModel& r, int T, std::mt19937_64* rng) {
  Eigen::MatrixXd x(r.dof(), T);
  std::normal_distribution<double> n(0, 0.4);
  for (int t = 0; t < T; ++t)
    for (int j = 0; j < r.dof(); ++j) x(j, t) = r.home[j] + n(*rng);
  return x;
}

}  // namespace stylecost::test
