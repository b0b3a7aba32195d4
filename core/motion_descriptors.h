// Whole-motion descriptors psi(x) and the trajectory-level cost C = w^T ((psi - mean) / scale)
// (issue 25): what people judge over the whole motion (pace relative to its own peak, pauses,
// surges, jerk) and its path's shape, each a smooth function of the waypoints' states.
//
// The hand's speed profile along the executed spline, its peak and its ratios r to the peak:
// core/hand_profile.h. Samples in the middle 80% of the time count for the slow fractions.
//   0-4  slow fraction below tau = 0.1, 0.2, 0.3, 0.5, 0.7 of the peak: mean of
//        sigmoid((tau - r) / 0.02) (a smooth, peak-normalized speed distribution)
//   5-7  surges through tau = 0.3, 0.5, 0.7: half the smoothed total variation of
//        sigmoid((r - tau) / 0.02) (each rise through tau and fall back counts 1)
//   8    total variation of r (smoothed: sqrt(d^2 + 1e-6) - 1e-3)
//   9    mean squared hand jerk of the spline, m^2 / segment^6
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
// d (g^T psi) / d position (3 x T, added) and / d direction (3 x T, added), exact.
void MotionDescriptorsBackward(const WaypointStates& s, const Eigen::Ref<const Eigen::VectorXd>& g,
                               Eigen::Matrix3Xd* dpos, Eigen::Matrix3Xd* ddir);

// C(x) = w^T ((psi(x) - mean) / scale). The Hessian it adds is zero: psi couples every waypoint
// (outside the block-tridiagonal band) and w^T psi is neither convex nor a sum of squares; the
// optimizer's curvature is SSD's and the constraints' (measured: core/README.md).
class MotionDescriptorCost final : public Cost {
 public:
  // Throws InputError when the sizes are not kNumMotionDescriptors or a scale is not positive.
  MotionDescriptorCost(std::shared_ptr<const RobotModel> robot, Eigen::VectorXd weights,
                       Eigen::VectorXd mean, Eigen::VectorXd scale);
  const Eigen::VectorXd& weights() const { return w_; }
  const Eigen::VectorXd& mean() const { return mean_; }
  const Eigen::VectorXd& scale() const { return scale_; }
  // (psi - mean) / scale of some states.
  Eigen::VectorXd Standardized(const WaypointStates& s) const;
  double Value(const WaypointStates& s) const { return w_.dot(Standardized(s)); }
  bool HessianIsExact() const override { return false; }
  int ExpectedDof() const override { return robot_->dof(); }
  std::string Describe() const override { return "trajectory descriptors"; }

 private:
  double DoEval(const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::MatrixXd* grad) const override;
  void DoAddHessian(const Eigen::Ref<const Eigen::MatrixXd>&, double,
                    BlockTridiagonal*) const override {}
  std::shared_ptr<const RobotModel> robot_;
  Eigen::VectorXd w_, mean_, scale_;
};

}  // namespace stylecost
