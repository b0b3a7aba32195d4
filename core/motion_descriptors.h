// Whole-motion descriptors psi(x) and the trajectory-level cost C = w^T ((psi - mean) / scale)
// (issue 25): what people judge over the whole motion (pace relative to its own peak, pauses,
// surges, jerk) and its path's shape, each a smooth function of the waypoints' states.
//
// The hand's speed profile along the executed spline, its peak and its ratios r to the peak:
// core/hand_profile.h. Samples in the middle 80% of the time count for the slow fractions.
//   0-4  slow fraction below tau = 0.1, 0.2, 0.3, 0.5, 0.7 of the peak: mean of
//        sigmoid((tau - r) / 0.06) (a smooth, peak-normalized speed distribution)
//   5-7  surges through tau = 0.3, 0.5, 0.7: half the smoothed total variation of
//        sigmoid((r - tau) / 0.06) (each rise through tau and fall back counts 1)
//   8    total variation of r (smoothed: sqrt(d^2 + 1e-4) - 1e-2)
//   9    RMS hand jerk of the spline, m / segment^3 (sqrt(mean ||jerk||^2 + 1e-6))
//   10   lift: mean height above the straight line from start to goal height (m)
//   11   pointing up: mean z of the pointing direction
//   12   peak hand speed (m / segment)
//   13   hand path length (m)
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "core/cost.h"
#include "core/style_features.h"

namespace stylecost {

constexpr int kNumMotionDescriptors = 14;
const std::vector<std::string>& MotionDescriptorNames();  // "slow_0.1", ..., "path_length"

Eigen::VectorXd MotionDescriptors(const WaypointStates& s);
// A fixed spread of each descriptor (its sd over 1,504 executed held-out motions of the three
// tasks, rounded): the unit the trajectory cost standardizes by. Fixed, not the labelled
// motions' own sd: a batch's motions are variations of one plan, and their tiny spreads made
// the clipped cost a near-step function that Ipopt could not optimize.
const Eigen::VectorXd& MotionDescriptorScales();
// d (g^T psi) / d position (3 x T, added) and / d direction (3 x T, added), exact.
void MotionDescriptorsBackward(const WaypointStates& s, const Eigen::Ref<const Eigen::VectorXd>& g,
                               Eigen::Matrix3Xd* dpos, Eigen::Matrix3Xd* ddir);

// z = c tanh(((psi - mean) / scale) / c), c = kDescriptorClip = 3: each descriptor standardized
// and softly clipped at 3 (the labelled motions' sd), so that a cost on z is bounded and planning
// cannot buy ever more of one descriptor far beyond what the labels saw (with plain standardized
// descriptors, Ipopt drove the jerk up without bound: the cost fell to -16 against SSD's ~3).
constexpr double kDescriptorClip = 3;
Eigen::VectorXd StandardizedDescriptors(const Eigen::VectorXd& psi, const Eigen::VectorXd& mean,
                                        const Eigen::VectorXd& scale);

// The Hessian of w^T z(psi) in the hand's positions (3T x 3T, column-major over position
// (3 x T)), directions held: forward differences (h = 1e-6 m) of the exact gradient,
// symmetrized; with psd, its negative eigenvalues are set to 0.
Eigen::MatrixXd DescriptorPositionHessian(const WaypointStates& s, const Eigen::VectorXd& w,
                                          const Eigen::VectorXd& mean, const Eigen::VectorXd& scale,
                                          bool psd);

// C(x) = w^T z(psi(x)). psi couples every waypoint (outside the block-tridiagonal band) and
// w^T z is neither convex nor a sum of squares. The planner uses its dense Hessian
// (HasDenseHessian): J_p^T H_p J_p, H_p = DescriptorPositionHessian(psd) and J_p the hand's
// position Jacobians (Gauss-Newton through forward kinematics: the kinematics' curvature, and
// the directions' (only `pointing_up`, linear in them) are left out). Measured on 30 random
// instances (hesitant, 16 labels, T = 10): with it 29-30 of 30 planned, median 51 iterations and
// 73 ms (SSD: 11 and 22 ms); with Ipopt's limited-memory quasi-Newton Hessian 28 of 30, median
// 947 ms; with a dense damped-BFGS Hessian of this term beside the exact others, 27 of 30 and
// 69 ms; with the full Hessian in the joints (finite differences of the joint gradient, the
// kinematics' curvature included) 30 of 30, the same 52 median iterations at twice the time per
// iteration. With only the banded metric below, carry's 5 shipped instances took 1,497 iterations
// against 177 (tests/tasks/planning_test.cc). The banded AddHessian is kDescriptorMetric times
// SSD's (constant, PSD).
constexpr double kDescriptorMetric = 1.0;
class MotionDescriptorCost final : public Cost {
 public:
  // Throws InputError when the sizes are not kNumMotionDescriptors or a scale is not positive.
  MotionDescriptorCost(std::shared_ptr<const RobotModel> robot, Eigen::VectorXd weights,
                       Eigen::VectorXd mean, Eigen::VectorXd scale);
  const Eigen::VectorXd& weights() const { return w_; }
  const Eigen::VectorXd& mean() const { return mean_; }
  const Eigen::VectorXd& scale() const { return scale_; }
  // z of some states (StandardizedDescriptors).
  Eigen::VectorXd Standardized(const WaypointStates& s) const;
  double Value(const WaypointStates& s) const { return w_.dot(Standardized(s)); }
  bool HessianIsExact() const override { return false; }
  bool HasDenseHessian() const override { return true; }
  int ExpectedDof() const override { return robot_->dof(); }
  std::string Describe() const override { return "trajectory descriptors"; }

 private:
  double DoEval(const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::MatrixXd* grad) const override;
  void DoAddHessian(const Eigen::Ref<const Eigen::MatrixXd>& x, double weight,
                    BlockTridiagonal* H) const override;
  void DoAddDenseHessian(const Eigen::Ref<const Eigen::MatrixXd>& x, double weight,
                         Eigen::MatrixXd* H) const override;
  std::shared_ptr<const RobotModel> robot_;
  Eigen::VectorXd w_, mean_, scale_;
};

}  // namespace stylecost
