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

// C(x) = w^T z(psi(x)). psi couples every waypoint (outside the block-tridiagonal band) and
// w^T z is neither convex nor a sum of squares, so the Hessian it adds is a metric, not its own:
// kDescriptorMetric times SSD's (constant, PSD). With it (or none), Ipopt crawled (steps of
// 2-20% of its direction, the dual infeasibility stuck near 1) to the iteration limit on most
// of carry's instances, so the cost asks for Ipopt's limited-memory quasi-Newton Hessian
// (PrefersQuasiNewton): carry's five instances all planned with it, two of them after the
// ladder's restarts.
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
  bool PrefersQuasiNewton() const override { return true; }
  int ExpectedDof() const override { return robot_->dof(); }
  std::string Describe() const override { return "trajectory descriptors"; }

 private:
  double DoEval(const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::MatrixXd* grad) const override;
  void DoAddHessian(const Eigen::Ref<const Eigen::MatrixXd>& x, double weight,
                    BlockTridiagonal* H) const override;
  std::shared_ptr<const RobotModel> robot_;
  Eigen::VectorXd w_, mean_, scale_;
};

}  // namespace stylecost
