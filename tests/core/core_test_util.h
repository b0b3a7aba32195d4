// Helpers for core's tests, which run without MuJoCo: the shipped scenes' collision worlds from
// their world files (tests/data/worlds/, kept equal to what sim/ builds by a sim test), random
// configurations, temporary files.
#pragma once

#include <unistd.h>

#include <Eigen/Core>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <string>

#include "core/cost.h"
#include "core/world_io.h"

namespace stylecost::test {

// A shipped scene's world ("carry", "place", "handover"), read once.
class SceneWorld {
 public:
  explicit SceneWorld(const std::string& name)
      : world_(ReadWorldFile(std::string(STYLECOST_TEST_DATA) + "/worlds/" + name + ".json")) {}
  const CollisionWorld& world() const { return world_; }

 private:
  CollisionWorld world_;
};
inline std::shared_ptr<const SceneWorld> World(const std::string& name) {
  static std::map<std::string, std::shared_ptr<const SceneWorld>> cache;
  auto& w = cache[name];
  if (!w) w = std::make_shared<SceneWorld>(name);
  return w;
}

// A rows x cols matrix uniform in [-1, 1] from a seed (Eigen's Random is unseeded).
inline Eigen::MatrixXd UniformMatrix(int rows, int cols, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::MatrixXd m(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) m(i, j) = u(rng);
  return m;
}
inline Eigen::VectorXd UniformVector(int n, uint64_t seed) { return UniformMatrix(n, 1, seed); }

// SSD alone, as the planner's cost.
inline WeightedSumCost Ssd() {
  WeightedSumCost c;
  c.AddCost("ssd", std::make_shared<SsdCost>(), 1.0);
  return c;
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

// Exact signed distance from a point (hull frame) to a convex hull: the nearest point of its
// triangles (projection onto the plane, else the nearest edge point), negative inside.
inline double HullPointDistance(const ConvexHull& h, const Eigen::Vector3d& p) {
  double nearest = 1e300;
  for (const auto& t : h.faces) {
    const Eigen::Vector3d a = h.vertices[t[0]], b = h.vertices[t[1]], c = h.vertices[t[2]];
    Eigen::Matrix<double, 3, 2> E;
    E << b - a, c - a;
    const Eigen::Vector2d uv = (E.transpose() * E).ldlt().solve(E.transpose() * (p - a));
    if (uv.minCoeff() >= 0 && uv.sum() <= 1) {
      nearest = std::min(nearest, (a + E * uv - p).norm());
      continue;
    }
    for (const auto& [s, d] :
         {std::pair{a, Eigen::Vector3d(b - a)}, std::pair{a, Eigen::Vector3d(c - a)},
          std::pair{b, Eigen::Vector3d(c - b)}}) {
      const double u = std::clamp((p - s).dot(d) / d.squaredNorm(), 0.0, 1.0);
      nearest = std::min(nearest, (s + u * d - p).norm());
    }
  }
  return h.PlaneDistance(p, nullptr) < 0 ? -nearest : nearest;
}

// A fresh directory of this process: CTest runs test cases in parallel processes, so two cases
// that name the same directory do not share it.
inline std::filesystem::path TempDir(const std::string& name) {
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() / (name + "_" + std::to_string(getpid()));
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
