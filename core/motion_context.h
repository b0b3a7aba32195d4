// Motion context: what each step of a trajectory means relative to the whole motion, for costs
// that are sums over steps but must judge pace, pauses and surges (issue 25; a hesitant motion
// is slow *relative to its own peak*, which no single step's absolute speed says).
//
// Step t (t = 1 .. T - 1) has a hand step h_t = ||p_t - p_{t-1}|| (m per step) and a joint step
// j_t = ||q_t - q_{t-1}|| (rad per step), each smoothed within eps = 1e-3 of a standstill
// (sqrt(||.||^2 + eps^2) - eps, as the velocity feature), so that a pause has no kink; h_0 = j_0
// = 0. The motion's peak is a smooth maximum, the p-norm (sum_k h_k^p + delta^p)^(1/p) with p =
// 10 (between max h and 9^(1/10) = 1.25 max h for T = 10; differentiable at two equal peaks),
// its mean (sum_k h_k) / (T - 1) + delta, its length L = sum_k h_k + delta (delta = 1e-4: a
// motion standing still has ratios 0, not 0 / 0). The context of step t, 8 values:
//   0 h_t (m)          1 j_t (rad)         2 h_t / peak_h     3 h_t / mean_h
//   4 j_t / peak_j     5 j_t / mean_j      6 (h_1 + .. + h_t) / L (fraction of the path done)
//   7 h_{t-1} / peak_h (the previous step's ratio, 0 for t <= 1: a step sees a surge begin)
// Every value depends on the whole motion through the normalizers: gradients are exact and dense
// (MotionContextBackward); LocalMotionJacobians are the derivatives with the normalizers held
// fixed, for a block-tridiagonal Gauss-Newton approximation.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/style_features.h"

namespace stylecost {

constexpr int kMotionContextSize = 8;

struct MotionContext {
  Eigen::MatrixXd values;  // kMotionContextSize x T
  // Intermediate quantities (for the derivatives).
  Eigen::VectorXd hand, joint;  // h_t, j_t (T; entry 0 is 0)
  Eigen::Matrix3Xd hand_dir;    // d h_t / d p_t (3 x T; column 0 zero)
  Eigen::MatrixXd joint_dir;    // d j_t / d q_t (D x T; column 0 zero)
  double hand_peak = 0, hand_mean = 0, joint_peak = 0, joint_mean = 0, length = 0;
};

MotionContext ComputeMotionContext(const WaypointStates& s);
// The values only (kMotionContextSize x T).
Eigen::MatrixXd MotionContextValues(const WaypointStates& s);

// Given G = dC/d values (kMotionContextSize x T), adds dC/d position (3 x T) and dC/d q (D x T),
// exact (through the normalizers).
void MotionContextBackward(const MotionContext& c, const Eigen::Ref<const Eigen::MatrixXd>& G,
                           Eigen::Matrix3Xd* dpos, Eigen::MatrixXd* dq);

// Step t's values' derivatives with the normalizers (peaks, means, length and the path done before
// t - 1) held fixed: d values_t / d p_{t-k} (kMotionContextSize x 3) and d values_t / d q_{t-k}
// (kMotionContextSize x D) for k = 0, 1 (zero where t - k < 0).
struct LocalMotionJacobian {
  Eigen::MatrixXd dp[2], dq[2];
};
LocalMotionJacobian LocalMotionJacobians(const MotionContext& c, int t);

}  // namespace stylecost
