// Shared helpers for the tests: shipped scenes and random configurations.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <fstream>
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

// A fresh, empty directory under the system's temporary directory.
inline std::filesystem::path TempDir(const std::string& name) {
  const std::filesystem::path d = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// Writes text to dir/name; returns the path.
inline std::string WriteText(const std::filesystem::path& dir, const std::string& name,
                             const std::string& text) {
  const std::string p = (dir / name).string();
  std::ofstream(p) << text;
  return p;
}

}  // namespace stylecost::test
