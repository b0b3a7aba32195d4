// Distances between the arm's collision shapes and the scene (FCL), with nearest points and
// analytic gradients (normal times point Jacobian).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/collision/segment_distance.h"
#include "core/kinematics.h"
#include "core/world.h"

namespace stylecost {

// Signed distance of a pair and where it is attained (world frame, metres).
struct PairDistance {
  double distance = 0;  // > 0 apart, < 0 penetrating (depth)
  bool capped = false;  // true: a lower bound proved distance >= cap; points are not set
  Eigen::Vector3d point_a = Eigen::Vector3d::Zero(), point_b = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit; moving a along it increases distance
};

// Per-thread workspace over a CollisionWorld: FCL objects and forward kinematics at one
// configuration. Not thread-safe; make one per thread.
class CollisionChecker {
 public:
  explicit CollisionChecker(const CollisionWorld& world);
  ~CollisionChecker();
  CollisionChecker(const CollisionChecker&) = delete;
  CollisionChecker& operator=(const CollisionChecker&) = delete;

  const CollisionWorld& world() const { return world_; }
  // Forward kinematics and shape poses at q (dim robot.dof()).
  void SetConfiguration(const Eigen::Ref<const Eigen::VectorXd>& q);
  const KinematicsData& kinematics() const { return kin_; }
  // World pose of shape i at the current configuration.
  const Eigen::Isometry3d& shape_pose(int i) const { return shape_pose_[i]; }

  // Distance of pair p. If a cheap lower bound already shows distance >= cap the result is
  // {cap, capped = true} without calling FCL; *lower_bound (if given) then receives that bound
  // (>= cap), else the distance.
  PairDistance Distance(int p, double cap = 1e9, double* lower_bound = nullptr);
  // Gradient (dim dof) of Distance(p) with respect to q: n^T (J_a(point_a) - J_b(point_b)).
  void DistanceGradient(int p, const PairDistance& d, Eigen::Ref<Eigen::VectorXd> grad);
  // Smallest distance over all pairs; *pair (may be null) receives its index.
  double MinDistance(int* pair, double cap = 1e9);
  // Exact distance queries made so far (pairs the lower bound capped are not counted), and
  // those of them that FCL answered (the rest are closed-form: see closed_form()).
  uint64_t narrow_queries() const { return narrow_queries_; }
  uint64_t fcl_queries() const { return fcl_queries_; }
  // Pairs of an arm capsule or sphere with a sphere, capsule, box, cylinder or another arm
  // capsule or sphere are measured in closed form (exact) rather than by FCL's GJK (within
  // ~1e-4 relative); false: FCL for every pair (for comparisons).
  void set_closed_form(bool on) { closed_form_ = on; }
  bool closed_form() const { return closed_form_; }
  // Names of the pairs closer than `threshold` ("hand_g / table (-0.013 m)").
  std::vector<std::string> PairsCloserThan(double threshold);

 private:
  // A lower bound of pair p's distance: bounding spheres, and where they are below cap, the
  // core against the obstacle (exact for boxes, spheres and capsules; cylinders as capsules),
  // or for a convex hull its separation along the centres' direction and a box's axes.
  double LowerBound(int p, double cap) const;
  const CollisionWorld& world_;
  KinematicsData kin_;
  std::vector<Eigen::Isometry3d> shape_pose_;  // world
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Eigen::MatrixXd Ja_, Jb_;
  // The distance between a's core and b (b's core if b is an arm shape) and nearest points
  // (world), in closed form; false: the pair's kinds have none (FCL then).
  bool CoreDistance(int p, double* core, Eigen::Vector3d* ca, Eigen::Vector3d* cb) const;
  uint64_t narrow_queries_ = 0, fcl_queries_ = 0;
  bool closed_form_ = true;
};

}  // namespace stylecost
