// Style features and the featurized cost C^F(x) = w^T phi(x) (paper, Section II-B).
//
// Features read the states of the T waypoints: joints, end-effector position and pointing
// direction (world frame, metres). When a cost is optimized, the states come from forward
// kinematics of the waypoints, and gradients and Hessians are exact (through the point
// Jacobians and point Hessians of the end effector and of a point 1 m along its pointing axis);
// when it scores an executed motion, the states come from the MuJoCo-tracked motion sampled at
// the waypoint times (learn/ converts them).
//
// Features: radius (mean horizontal distance of the end effector from the base, m), height
// (mean end-effector height above the base, m), orientation (mean angle between world +z and
// the pointing direction, rad; smoothed within a few degrees of straight up and down), velocity (T
// - 1 values: ||x[i+1] - x[i]||, rad, smoothed within 0.001 rad of a standstill:
// sqrt(||.||^2 + 0.001^2) - 0.001, so that a cost rewarding a pause has no kink at its optimum).
// A new feature is one small class deriving from Feature,
// registered in MakeFeature.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "core/cost.h"
#include "core/kinematics.h"

namespace stylecost {

struct WaypointStates {
  Eigen::MatrixXd q;           // D x T, rad
  Eigen::Matrix3Xd position;   // 3 x T, end-effector position, world, m
  Eigen::Matrix3Xd direction;  // 3 x T, unit pointing direction (the ee site's z axis), world
  Eigen::Vector3d base = Eigen::Vector3d::Zero();  // the arm's base, world, m
  int T() const { return static_cast<int>(q.cols()); }
  int D() const { return static_cast<int>(q.rows()); }
};

// States of the waypoints x (D x T) by forward kinematics; `kin` (if not null) receives the
// forward kinematics of each waypoint, for MakeFeatureGeometry.
WaypointStates KinematicStates(const RobotModel& robot, const Eigen::Ref<const Eigen::MatrixXd>& x,
                               std::vector<KinematicsData>* kin = nullptr);

// The whole motion rotated by theta (rad) about the vertical axis through the base: positions
// and directions rotate, and joint `base_joint` (a vertical joint through the base: j1 of the
// arm) turns by theta, so the states stay consistent (paper, Section II-E augmentation).
WaypointStates RotateAboutBase(const WaypointStates& s, double theta, int base_joint = 0);

// Kinematic quantities at the waypoints, shared by the features' derivatives.
struct FeatureGeometry {
  const RobotModel* robot = nullptr;
  const WaypointStates* states = nullptr;
  std::vector<KinematicsData> kin;  // per waypoint
  std::vector<Eigen::MatrixXd> Jp;  // 3 x D: d position / d q, per waypoint
  std::vector<Eigen::MatrixXd> Jd;  // 3 x D: d direction / d q, per waypoint
  // H += scale * n . d^2 position / dq^2 at waypoint t.
  void AddPositionHessian(int t, const Eigen::Vector3d& n, double scale,
                          Eigen::Ref<Eigen::MatrixXd> H) const;
  // H += scale * n . d^2 direction / dq^2 at waypoint t.
  void AddDirectionHessian(int t, const Eigen::Vector3d& n, double scale,
                           Eigen::Ref<Eigen::MatrixXd> H) const;
};
// `kin`: the waypoints' forward kinematics from KinematicStates (computed here when empty).
FeatureGeometry MakeFeatureGeometry(const RobotModel& robot, const WaypointStates& s,
                                    std::vector<KinematicsData> kin = {});

class Feature {
 public:
  virtual ~Feature() = default;
  virtual std::string name() const = 0;
  virtual int Size(int T) const = 0;  // number of values for T waypoints
  virtual void Values(const WaypointStates& s, Eigen::Ref<Eigen::VectorXd> out) const = 0;
  // grad (D x T) += d (w^T f) / dx and, when H is not null, H += d^2 (w^T f) / dx^2 (exact).
  virtual void AddDerivatives(const FeatureGeometry& g, const Eigen::Ref<const Eigen::VectorXd>& w,
                              Eigen::MatrixXd* grad, BlockTridiagonal* H) const = 0;
};

// "radius", "height", "orientation", "velocity". Throws InputError for another name.
std::shared_ptr<const Feature> MakeFeature(const std::string& name);
std::vector<std::string> FeatureNames();

// C^F(x) = w^T phi(x) for trajectories of exactly T waypoints (the velocity feature has T - 1
// weights). Its exact Hessian is indefinite (w may reward height, which is concave in the
// joints); by default AddHessian adds a convex approximation instead: each waypoint's block of
// the per-waypoint features projected onto the PSD cone, and each velocity term only where its
// weight is positive (where it is convex). With an indefinite Hessian Ipopt had to add ~100 I
// to it and stalled (iteration limits on most instances); kExact is for checking.
class FeaturizedCost final : public Cost {
 public:
  enum class HessianMode { kConvex, kExact };
  // Throws InputError when the weights do not match the features' sizes for T.
  FeaturizedCost(std::shared_ptr<const RobotModel> robot, std::vector<std::string> features,
                 Eigen::VectorXd weights, int T, HessianMode mode = HessianMode::kConvex);
  HessianMode hessian_mode() const { return mode_; }
  const std::vector<std::string>& feature_names() const { return names_; }
  const Eigen::VectorXd& weights() const { return w_; }
  int T() const { return T_; }
  int num_weights() const { return static_cast<int>(w_.size()); }
  // phi of some states (T must match).
  Eigen::VectorXd Features(const WaypointStates& s) const;
  // Label of each weight ("radius", "velocity[3]").
  std::vector<std::string> WeightLabels() const;
  bool HessianIsExact() const override { return mode_ == HessianMode::kExact; }
  int ExpectedDof() const override { return robot_->dof(); }
  std::string Describe() const override;

 private:
  double DoEval(const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::MatrixXd* grad) const override;
  void DoAddHessian(const Eigen::Ref<const Eigen::MatrixXd>& x, double weight,
                    BlockTridiagonal* H) const override;
  void CheckT(const Eigen::Ref<const Eigen::MatrixXd>& x) const;
  std::shared_ptr<const RobotModel> robot_;
  std::vector<std::string> names_;
  std::vector<std::shared_ptr<const Feature>> features_;
  std::vector<int> offset_;  // start of each feature's weights
  Eigen::VectorXd w_;
  int T_;
  HessianMode mode_;
};

// Sizes of the features for T waypoints, summed.
int FeatureDimension(const std::vector<std::string>& features, int T);

}  // namespace stylecost
