// Motion context: what each step of a trajectory means relative to the whole motion, for costs
// that are sums over steps but must judge pace, pauses and surges (issue 25; a hesitant motion
// is slow *relative to its own peak*, which no single step's absolute speed says).
//
// Step t (t = 1 .. T - 1, the segment from waypoint t - 1 to t) has a hand step h_t = ||p_t -
// p_{t-1}|| (m per step) and a joint step j_t = ||q_t - q_{t-1}|| (rad per step), each smoothed
// within eps = 1e-3 of a standstill (sqrt(||.||^2 + eps^2) - eps, as the velocity feature), so
// that a pause has no kink; the hand's speed along the executed spline relative to the whole
// motion's smooth peak (core/hand_profile.h) at four points of the segment; the fraction of the
// path done, (h_1 + .. + h_t) / (L + delta) with L = sum_k h_k, delta = 1e-4; and the segment's
// jerk. The context of step t, 8 values (all 0 for t = 0):
//   0 h_t (m)           1 j_t (rad)
//   2-5 r (speed / peak) at 0, 1/4, 1/2 and 3/4 of the segment
//   6 fraction of the path done
//   7 ||jerk|| of the segment's spline (m / segment^3, smoothed within 1e-4)
// The ratios and the path fraction depend on the whole motion through the peak and L: gradients
// are exact and dense (MotionContextBackward); LocalMotionJacobians are the derivatives with the
// normalizers held fixed and only the segment's two waypoints kept, for a block-tridiagonal
// Gauss-Newton approximation.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/hand_profile.h"
#include "core/style_features.h"

namespace stylecost {

constexpr int kMotionContextSize = 8;

struct MotionContext {
  Eigen::MatrixXd values;  // kMotionContextSize x T
  // Intermediate quantities (for the derivatives).
  Eigen::VectorXd hand, joint;  // h_t, j_t (T; entry 0 is 0)
  Eigen::Matrix3Xd hand_dir;    // d h_t / d p_t (3 x T; column 0 zero)
  Eigen::MatrixXd joint_dir;    // d j_t / d q_t (D x T; column 0 zero)
  double length = 0;            // L + delta (m)
  HandProfile profile;
};

MotionContext ComputeMotionContext(const WaypointStates& s);
// The values only (kMotionContextSize x T).
Eigen::MatrixXd MotionContextValues(const WaypointStates& s);

// Given G = dC/d values (kMotionContextSize x T), adds dC/d position (3 x T) and dC/d q (D x T),
// exact (through the normalizers).
void MotionContextBackward(const MotionContext& c, const Eigen::Ref<const Eigen::MatrixXd>& G,
                           Eigen::Matrix3Xd* dpos, Eigen::MatrixXd* dq);

// Step t's values' derivatives with the normalizers (the peak, L and the path done before t - 1)
// held fixed and the tangents' outer waypoints left out: d values_t / d p_{t-k}
// (kMotionContextSize x 3) and d values_t / d q_{t-k} (kMotionContextSize x D) for k = 0, 1.
struct LocalMotionJacobian {
  Eigen::MatrixXd dp[2], dq[2];
};
LocalMotionJacobian LocalMotionJacobians(const MotionContext& c, int t);

}  // namespace stylecost
