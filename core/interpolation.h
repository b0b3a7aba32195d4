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

// Path point at phase tau in [0, T - 1] (tau = t is waypoint t). x is D x T.
Eigen::VectorXd PathPoint(const Eigen::Ref<const Eigen::MatrixXd>& x, double tau);

}  // namespace stylecost
