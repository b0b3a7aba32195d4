// Shared helpers for the tests: shipped scenes and random configurations.
#pragma once

#include <Eigen/Core>
#include <random>
#include <string>

#include "sim/mujoco_model.h"
#include "tasks/task.h"

namespace stylecost::test {

inline std::string ScenePath(const std::string& name) {
  return DefaultAssetsDir() + "/scenes/" + name + "/scene.xml";
}

// Uniform in the joint limits, continuous joints within [-pi, pi].
inline Eigen::VectorXd RandomConfiguration(const RobotModel& r, std::mt19937_64* rng) {
  Eigen::VectorXd q(r.dof());
  for (int j = 0; j < r.dof(); ++j) {
    const double lo = std::max(r.lower[j], -M_PI), hi = std::min(r.upper[j], M_PI);
    q[j] = std::uniform_real_distribution<double>(lo, hi)(*rng);
  }
  return q;
}

}  // namespace stylecost::test
