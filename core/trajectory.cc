#include "core/trajectory.h"

#include "core/error.h"

namespace stylecost {

double Trajectory::time(int t) const {
  return duration * t / static_cast<double>(num_waypoints() - 1);
}

std::vector<double> Trajectory::times() const {
  std::vector<double> out(num_waypoints());
  for (int t = 0; t < num_waypoints(); ++t) out[t] = time(t);
  return out;
}

void Trajectory::Validate(const std::string& what) const {
  if (num_waypoints() < 3)
    throw InputError(what + ": expected at least 3 waypoints, got " +
                     std::to_string(num_waypoints()));
  if (num_waypoints() > kMaxWaypoints)
    throw InputError(what + ": expected at most " + std::to_string(kMaxWaypoints) +
                     " waypoints, got " + std::to_string(num_waypoints()));
  if (!waypoints.allFinite()) throw InputError(what + ": waypoints contain NaN or infinity");
  if (!(duration > 0.0) || !(duration <= kMaxDuration))
    throw InputError(what + ": duration_s: expected a positive number of seconds <= " +
                     std::to_string(static_cast<int>(kMaxDuration)) + ", got " +
                     std::to_string(duration));
}

Eigen::MatrixXd StraightLine(const Eigen::VectorXd& start, const Eigen::VectorXd& goal, int T) {
  Eigen::MatrixXd x(start.size(), T);
  for (int t = 0; t < T; ++t) {
    const double a = t / static_cast<double>(T - 1);
    x.col(t) = (1.0 - a) * start + a * goal;
  }
  return x;
}

}  // namespace stylecost
