// The path between waypoints: a cubic Hermite (Catmull-Rom) spline through the waypoints with
// tangents m[t] = (x[t+1] - x[t-1]) / 2 inside and zero velocity at both ends. Each point of
// segment s (between x[s] and x[s+1]) is a fixed linear combination of x[s-1..s+2], so the
// collision constraints along it keep a fixed sparsity. Planning checks this path and execution
// (sim/) tracks this same path.
#pragma once

#include <Eigen/Core>
#include <array>

namespace stylecost {

// Coefficients of q(s, alpha) = sum_k weight[k] * x[index[k]], alpha in [0, 1].
// Unused entries have index -1 and weight 0 (near the ends).
struct SplineWeights {
  std::array<int, 4> index{{-1, -1, -1, -1}};
  std::array<double, 4> weight{{0, 0, 0, 0}};
};

// Weights of the path point in segment s (0 <= s <= T - 2) at fraction alpha.
SplineWeights PathWeights(int T, int s, double alpha);
// Weights of d q / d alpha (per segment; divide by the segment duration for rad/s).
SplineWeights PathVelocityWeights(int T, int s, double alpha);

// Weights of d^2 q / d alpha^2 (divide by the squared segment duration for rad/s^2). The
// spline is C1: acceleration jumps at the waypoints.
SplineWeights PathAccelerationWeights(int T, int s, double alpha);

// Path point at phase tau in [0, T - 1] (tau = t is waypoint t). x is D x T.
Eigen::VectorXd PathPoint(const Eigen::Ref<const Eigen::MatrixXd>& x, double tau);

// Position (rad), velocity (rad/s) and acceleration (rad/s^2) of the path of x (D x T) at time
// t (s) when the waypoints are equally spaced over `duration` (s). Clamped to [0, duration]:
// before and after, the path rests at its end points.
struct PathState {
  Eigen::VectorXd q, qd, qdd;
};
PathState PathAtTime(const Eigen::Ref<const Eigen::MatrixXd>& x, double duration, double t);
// The same into `out` (no allocation once its vectors have the right size).
void PathAtTime(const Eigen::Ref<const Eigen::MatrixXd>& x, double duration, double t,
                PathState* out);

}  // namespace stylecost
