// Constraints of Eq. 1 along the interpolated path (core/interpolation.h), over the interior
// waypoints x[1..T-2] (start and goal are fixed):
//  - collision: one row per (segment s, pair p) (or per arm shape, see group_by_shape):
//      g = softmin_{k, p} min(cap, d_p(q(s, alpha_k))) >= margin,  alpha_k = k / K, k = 0..K,
//    over the samples k (and the pairs p of the group):
//    a smooth lower bound of the minimum; capping lets far pairs skip FCL entirely. Few rows
//    keep the KKT factorization (core/kkt_solver.h) cheap;
//  - joint limits between waypoints: one linear row per (segment, interior sample, limited
//    joint): lower <= q_j(s, alpha_k) <= upper (the spline can overshoot a waypoint).
// The Jacobian sparsity is fixed at construction: row (s, a) touches the interior waypoints among
// x[s-1..s+2] and only the joints that move the shapes involved.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/collision/collision.h"
#include "core/config_rule.h"
#include "core/interpolation.h"

namespace stylecost {

struct PathConstraintOptions {
  double margin = 0.02;         // required clearance (m)
  double cap_distance = 0.12;   // distances above this are reported as this (m); > margin
  int samples_per_segment = 3;  // K >= 2: path points alpha = k / K per segment
  // One row per (segment, arm shape) over all its partners (fewer rows,
  // ~2x cheaper iterations, but converged less reliably here) instead of per (segment, pair).
  bool group_by_shape = false;
  // m; smoothing of the min over a segment's samples (the soft-min lies up to
  // tau log(K + 1) below their minimum; the planner's refinements, which double K, lower tau
  // to keep that bound)
  double softmin_temperature = 0.004;
  bool path_joint_limits = true;  // add the linear joint-limit rows
  double limit_inset = 0.003;     // rad; those rows keep this far inside, for the spline
                                  // between their samples
  template <class V>
  void Visit(V& v) {
    v("margin", margin, Rule::NonNegative());
    v("cap_distance", cap_distance, Rule::Positive());
    v("samples_per_segment", samples_per_segment, Rule::AtLeast(2));
    v("group_by_shape", group_by_shape);
    v("softmin_temperature", softmin_temperature, Rule::Positive());
    v("path_joint_limits", path_joint_limits);
    v("limit_inset", limit_inset, Rule::NonNegative());
  }
};

class PathConstraints {
 public:
  // T >= 3 waypoints; start and goal are fixed and not variables. Optional masks select which
  // pairs (world.pairs.size()) get collision rows and which joints (dof) get path-limit rows;
  // null: all.
  PathConstraints(const CollisionWorld& world, int T, const PathConstraintOptions& options,
                  const std::vector<char>* pair_mask = nullptr,
                  const std::vector<char>* joint_mask = nullptr);

  int num_variables() const { return dof_ * (T_ - 2); }  // interior waypoints, waypoint-major
  int num_rows() const { return static_cast<int>(lower_.size()); }
  int num_collision_rows() const { return num_collision_rows_; }
  int num_pairs_used() const { return static_cast<int>(used_pairs_.size()); }
  int num_nonzeros() const { return static_cast<int>(rows_.size()); }
  const std::vector<int>& jac_rows() const { return rows_; }
  const std::vector<int>& jac_cols() const { return cols_; }  // variable index
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }
  // Lowers the bound of the collision rows of the first and last segment when the start or goal
  // is within the soft-min allowance (tau log K + 1 mm) of the margin, to its clearance minus
  // that allowance.
  void RelaxEndRows(const Eigen::VectorXd& start_clearance, const Eigen::VectorXd& goal_clearance);
  // Widens the path-limit rows of the first and last segment to include the start and goal
  // values (which may sit within limit_inset of a limit).
  void RelaxEndLimitRows(const Eigen::VectorXd& start, const Eigen::VectorXd& goal);
  // Describes row r ("segment 3, forearm_g / vase").
  std::string RowName(int r) const;

  // Row values g (num_rows) and Jacobian values in jac_rows()/jac_cols() order (either may be
  // null) at the full trajectory x (D x T). `checker` must be built on the same world.
  void Eval(const Eigen::Ref<const Eigen::MatrixXd>& x, CollisionChecker* checker,
            Eigen::VectorXd* g, Eigen::VectorXd* jac) const;
  // H += sum_r lambda[r] * (Hessian of row r) over the interior variables (num_variables()^2,
  // dense, symmetric). Collision rows: the kinematic curvature n . d^2 p / dq^2 of each sample's
  // distance at its nearest points (the sliding of the nearest points is left out) plus the
  // exact curvature of the soft-min. Linear rows add nothing. Reuses the last Eval at the same x.
  void AddHessian(const Eigen::Ref<const Eigen::MatrixXd>& x, CollisionChecker* checker,
                  const Eigen::VectorXd& lambda, Eigen::Ref<Eigen::MatrixXd> H) const;

 private:
  const CollisionWorld& world_;
  int T_, dof_;
  PathConstraintOptions opt_;
  int num_collision_rows_ = 0;
  std::vector<int> rows_, cols_;
  std::vector<int> row_start_;  // first nonzero of each row (plus one past the end)
  Eigen::VectorXd lower_, upper_;
  std::vector<std::vector<int>> pair_joints_;  // joints that move pair p
  struct LimitRow {
    int s, k, joint;
  };
  struct Group {
    std::vector<int> pairs, joints;
  };  // pairs sharing their first shape
  std::vector<Group> groups_;
  std::vector<int> used_pairs_;  // pairs with a row, ascending
  // Samples of the last Eval (not thread-safe: one PathConstraints per solve and thread).
  struct Cache {
    Eigen::MatrixXd x, grad, q;
    std::vector<double> dist;
    std::vector<char> active;
    std::vector<PairDistance> pd;
    std::vector<KinematicsData> kin;  // forward kinematics of each sample (for AddHessian)
    bool has_grad = false;
  };
  mutable Cache cache_;
  // Samples of segment s in the soft-min: the fixed start and goal are constants (checked before
  // solving) and left out.
  int FirstSample(int s) const { return s == 0 ? 1 : 0; }
  int LastSample(int s) const {
    return s == T_ - 2 ? opt_.samples_per_segment - 1 : opt_.samples_per_segment;
  }
  // Minimum m and sum of exp(-(d - m) / tau) over group grp's samples in segment s (cache_).
  void SoftMin(int s, const Group& grp, double* m, double* sum) const;
  mutable Eigen::VectorXd jac_scratch_;
  mutable Eigen::MatrixXd hess_M_, hess_gbar_;     // AddHessian workspace
  mutable std::vector<Eigen::MatrixXd> hess_kin_;  // per (sample, pair) of a segment
  mutable std::vector<double> hess_w_;
  mutable std::vector<int> hess_ids_;
  mutable std::vector<SplineWeights> hess_sw_;
  std::vector<LimitRow> limit_rows_;
};

}  // namespace stylecost
