// A trajectory: D x T joint waypoints (radians), equally spaced in time over `duration` (s).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace stylecost {

// Bounds on every trajectory, task file and experiment (documented in tasks/README.md): more
// waypoints or a longer motion is refused as bad input rather than allocated.
constexpr int kMaxWaypoints = 1000;
constexpr double kMaxDuration = 600;  // s

struct Trajectory {
  Eigen::MatrixXd waypoints;  // D x T, column t is waypoint x[t] (radians)
  double duration = 3.0;      // seconds from x[0] to x[T-1]

  int dof() const { return static_cast<int>(waypoints.rows()); }
  int num_waypoints() const { return static_cast<int>(waypoints.cols()); }
  // Time of waypoint t (s): t * duration / (T - 1).
  double time(int t) const;
  std::vector<double> times() const;
  // Throws InputError naming `what` when T < 3 or T > kMaxWaypoints, a value is not finite,
  // or duration is not in (0, kMaxDuration] s.
  void Validate(const std::string& what) const;
};

// Waypoints on the straight joint-space line from `start` to `goal`, equally spaced (D x T).
Eigen::MatrixXd StraightLine(const Eigen::VectorXd& start, const Eigen::VectorXd& goal, int T);

}  // namespace stylecost
