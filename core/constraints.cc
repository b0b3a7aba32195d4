#include "core/constraints.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

#include "core/interpolation.h"

namespace stylecost {

PathConstraints::PathConstraints(const CollisionWorld& world, int T,
                                 const PathConstraintOptions& options)
    : world_(world), T_(T), dof_(world.robot.dof()), opt_(options) {
  if (T < 3) throw std::invalid_argument("PathConstraints: need T >= 3");
  if (opt_.samples_per_segment < 1) throw std::invalid_argument("samples_per_segment must be >= 1");
  if (!(opt_.cap_distance > opt_.margin))
    throw std::invalid_argument("cap_distance must exceed margin");
  const RobotModel& r = world.robot;
  for (const auto& pr : world.pairs) {
    std::set<int> js;
    for (int k = 0; k < 2; ++k)
      if (world.IsArmShape(pr[k]))
        for (int j : r.JointsMoving(world.shape(pr[k]).body)) js.insert(j);
    pair_joints_.emplace_back(js.begin(), js.end());
  }
  // Groups: the pairs whose first shape is arm shape a (obstacles and more distal links).
  for (int a = 0; opt_.group_by_shape && a < static_cast<int>(r.shapes.size()); ++a) {
    Group grp;
    std::set<int> js;
    for (int p = 0; p < static_cast<int>(world.pairs.size()); ++p)
      if (world.pairs[p][0] == a) {
        grp.pairs.push_back(p);
        js.insert(pair_joints_[p].begin(), pair_joints_[p].end());
      }
    grp.joints.assign(js.begin(), js.end());
    if (!grp.pairs.empty()) groups_.push_back(grp);
  }
  for (int p = 0; !opt_.group_by_shape && p < static_cast<int>(world.pairs.size()); ++p)
    groups_.push_back({{p}, pair_joints_[p]});
  std::vector<double> lo, hi;
  auto add_row = [&](int s, const std::vector<int>& joints, double l, double u) {
    row_start_.push_back(static_cast<int>(rows_.size()));
    const int row = static_cast<int>(lo.size());
    const SplineWeights w = PathWeights(T_, s, 0.5);  // layout only
    for (int k = 0; k < 4; ++k) {
      const int i = w.index[k];
      if (i <= 0 || i >= T_ - 1) continue;  // start and goal are not variables
      for (int j : joints) {
        rows_.push_back(row);
        cols_.push_back((i - 1) * dof_ + j);
      }
    }
    lo.push_back(l);
    hi.push_back(u);
  };
  const double inf = std::numeric_limits<double>::infinity();
  // Collision rows: (segment, pair) with the soft-min over the segment's samples, or one row
  // per (path sample, pair). Samples at the fixed start and goal are constants and skipped;
  // a sample shared by two segments belongs to the earlier one.
  for (int s = 0; s + 1 < T_; ++s) {
    if (opt_.softmin_samples) {
      samples_.push_back({s, -1});
    } else {
      for (int k = s == 0 ? 1 : 0; k < opt_.samples_per_segment; ++k) samples_.push_back({s, k});
    }
  }
  for (const auto& smp : samples_) {
    if (opt_.softmin_samples) {
      for (const Group& grp : groups_) add_row(smp.s, grp.joints, opt_.margin, inf);
    } else {
      for (size_t p = 0; p < world.pairs.size(); ++p)
        add_row(smp.s, pair_joints_[p], opt_.margin, inf);
    }
  }
  num_collision_rows_ = static_cast<int>(lo.size());
  if (opt_.path_joint_limits) {
    for (int s = 0; s + 1 < T_; ++s)
      for (int k = 1; k < opt_.samples_per_segment; ++k)
        for (int j = 0; j < dof_; ++j) {
          // A joint with a range of a full turn or more cannot be pushed out by the small
          // overshoot of the spline between waypoints that lie inside it by much.
          if (!(r.upper[j] - r.lower[j] < 2 * M_PI)) continue;
          limit_rows_.push_back({s, k, j});
          add_row(s, {j}, r.lower[j], r.upper[j]);
        }
  }
  row_start_.push_back(static_cast<int>(rows_.size()));
  lower_ = Eigen::Map<Eigen::VectorXd>(lo.data(), lo.size());
  upper_ = Eigen::Map<Eigen::VectorXd>(hi.data(), hi.size());
}

void PathConstraints::RelaxEndRows(const Eigen::VectorXd& start_clearance,
                                   const Eigen::VectorXd& goal_clearance) {
  const int P = static_cast<int>(world_.pairs.size());
  const int G = static_cast<int>(groups_.size());
  for (size_t i = 0; i < samples_.size(); ++i) {
    const int n = opt_.softmin_samples ? G : P;
    for (int c = 0; c < n; ++c) {
      const int row = static_cast<int>(i) * n + c;
      double cs = 1e9, cg = 1e9;
      if (opt_.softmin_samples) {
        for (int p : groups_[c].pairs) {
          cs = std::min(cs, start_clearance[p]);
          cg = std::min(cg, goal_clearance[p]);
        }
      } else {
        cs = start_clearance[c];
        cg = goal_clearance[c];
      }
      if (samples_[i].s == 0) lower_[row] = std::min(lower_[row], cs - 1e-4);
      if (samples_[i].s == T_ - 2) lower_[row] = std::min(lower_[row], cg - 1e-4);
    }
  }
}

std::string PathConstraints::RowName(int r) const {
  const int P = static_cast<int>(world_.pairs.size());
  if (r < num_collision_rows_ && opt_.softmin_samples) {
    const int G = static_cast<int>(groups_.size());
    const Group& grp = groups_[r % G];
    return "segment " + std::to_string(samples_[r / G].s) + ", " +
           world_.shape(world_.pairs[grp.pairs[0]][0]).name + " against " +
           std::to_string(grp.pairs.size()) + " shapes";
  }
  if (r < num_collision_rows_) {
    const Sample& smp = samples_[r / P];
    return "segment " + std::to_string(smp.s) +
           (smp.k >= 0 ? " sample " + std::to_string(smp.k) : "") + ", " + world_.PairName(r % P);
  }
  const LimitRow& l = limit_rows_.at(r - num_collision_rows_);
  return "segment " + std::to_string(l.s) + ", joint " + world_.robot.joint_names[l.joint] +
         " limit between waypoints";
}

void PathConstraints::Eval(const Eigen::Ref<const Eigen::MatrixXd>& x, CollisionChecker* checker,
                           Eigen::VectorXd* g, Eigen::VectorXd* jac) const {
  if (x.rows() != dof_ || x.cols() != T_)
    throw std::invalid_argument("PathConstraints::Eval: trajectory size mismatch");
  const int P = static_cast<int>(world_.pairs.size());
  const int K = opt_.samples_per_segment;
  if (g) g->resize(num_rows());
  if (jac) jac->setZero(num_nonzeros());
  // Per (segment, pair): the samples' distances d_k and gradients, combined by a soft-min
  //   g = m - tau log sum_k exp(-(d_k - m) / tau) <= min_k d_k,   m = min_k d_k,
  // which is smooth (the hard min switches between samples and stalls the solver) and never
  // above the true minimum, so g >= margin still implies clearance >= margin at every sample.
  if (!opt_.softmin_samples) {
    Eigen::VectorXd q(dof_), gq(dof_);
    for (size_t i = 0; i < samples_.size(); ++i) {
      const SplineWeights w = PathWeights(T_, samples_[i].s, samples_[i].k / static_cast<double>(K));
      q.setZero();
      for (int c = 0; c < 4; ++c)
        if (w.index[c] >= 0) q += w.weight[c] * x.col(w.index[c]);
      checker->SetConfiguration(q);
      for (int p = 0; p < P; ++p) {
        const int row = static_cast<int>(i) * P + p;
        const PairDistance d = checker->Distance(p, opt_.cap_distance);
        const bool act = !d.capped && d.distance < opt_.cap_distance;
        if (g) (*g)[row] = act ? d.distance : opt_.cap_distance;
        if (!jac || !act) continue;
        checker->DistanceGradient(p, d, gq);
        int nz = row_start_[row];
        for (int c = 0; c < 4; ++c) {
          const int t = w.index[c];
          if (t <= 0 || t >= T_ - 1) continue;
          for (int j : pair_joints_[p]) (*jac)[nz++] = w.weight[c] * gq[j];
        }
      }
    }
  }
  const double tau = opt_.softmin_temperature;
  std::vector<double> dist((K + 1) * P);
  std::vector<char> active((K + 1) * P);
  Eigen::MatrixXd grads(dof_, (K + 1) * P);
  std::vector<SplineWeights> sw(K + 1);
  Eigen::VectorXd q(dof_);
  for (int s = 0; opt_.softmin_samples && s + 1 < T_; ++s) {
    for (int k = 0; k <= K; ++k) {
      sw[k] = PathWeights(T_, s, k / static_cast<double>(K));
      q.setZero();
      for (int i = 0; i < 4; ++i)
        if (sw[k].index[i] >= 0) q += sw[k].weight[i] * x.col(sw[k].index[i]);
      checker->SetConfiguration(q);
      for (int p = 0; p < P; ++p) {
        const PairDistance d = checker->Distance(p, opt_.cap_distance);
        const int c = k * P + p;
        dist[c] = std::min(d.distance, opt_.cap_distance);
        active[c] = !d.capped && d.distance < opt_.cap_distance;
        if (jac && active[c]) checker->DistanceGradient(p, d, grads.col(c));
      }
    }
    const int G = static_cast<int>(groups_.size());
    for (int gi = 0; gi < G; ++gi) {
      const Group& grp = groups_[gi];
      const int row = s * G + gi;
      double m = opt_.cap_distance;
      for (int k = 0; k <= K; ++k)
        for (int p : grp.pairs) m = std::min(m, dist[k * P + p]);
      double sum = 0;
      for (int k = 0; k <= K; ++k)
        for (int p : grp.pairs) sum += std::exp(-(dist[k * P + p] - m) / tau);
      if (g) (*g)[row] = m - tau * std::log(sum);
      if (!jac) continue;
      const int nz0 = row_start_[row];
      for (int k = 0; k <= K; ++k)
        for (int p : grp.pairs) {
          const int c = k * P + p;
          if (!active[c]) continue;
          const double wk = std::exp(-(dist[c] - m) / tau) / sum;
          if (wk < 1e-12) continue;
          int nz = nz0;
          for (int i = 0; i < 4; ++i) {
            const int t = sw[k].index[i];
            if (t <= 0 || t >= T_ - 1) continue;
            for (int j : grp.joints) (*jac)[nz++] += wk * sw[k].weight[i] * grads(j, c);
          }
        }
    }
  }
  for (size_t l = 0; l < limit_rows_.size(); ++l) {
    const LimitRow& lr = limit_rows_[l];
    const int row = num_collision_rows_ + static_cast<int>(l);
    const SplineWeights w = PathWeights(T_, lr.s, lr.k / static_cast<double>(K));
    double v = 0.0;
    int nz = row_start_[row];
    for (int i = 0; i < 4; ++i) {
      const int t = w.index[i];
      if (t < 0) continue;
      v += w.weight[i] * x(lr.joint, t);
      if (jac && t > 0 && t < T_ - 1) (*jac)[nz++] = w.weight[i];
    }
    if (g) (*g)[row] = v;
  }
}

}  // namespace stylecost
