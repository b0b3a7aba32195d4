#include "core/planning/constraints.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

#include "core/interpolation.h"

namespace stylecost {

PathConstraints::PathConstraints(const CollisionWorld& world, int T,
                                 const PathConstraintOptions& options,
                                 const std::vector<char>* pair_mask,
                                 const std::vector<char>* joint_mask)
    : world_(world), T_(T), dof_(world.robot.dof()), opt_(options) {
  if (T < 3) throw std::invalid_argument("PathConstraints: need T >= 3");
  if (opt_.samples_per_segment < 2) throw std::invalid_argument("samples_per_segment must be >= 2");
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
      if (world.pairs[p][0] == a && (!pair_mask || (*pair_mask)[p])) {
        grp.pairs.push_back(p);
        js.insert(pair_joints_[p].begin(), pair_joints_[p].end());
      }
    grp.joints.assign(js.begin(), js.end());
    if (!grp.pairs.empty()) groups_.push_back(grp);
  }
  for (int p = 0; !opt_.group_by_shape && p < static_cast<int>(world.pairs.size()); ++p)
    if (!pair_mask || (*pair_mask)[p]) groups_.push_back({{p}, pair_joints_[p]});
  for (const Group& grp : groups_)
    used_pairs_.insert(used_pairs_.end(), grp.pairs.begin(), grp.pairs.end());
  std::sort(used_pairs_.begin(), used_pairs_.end());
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
  for (int s = 0; s + 1 < T_; ++s)
    for (const Group& grp : groups_) add_row(s, grp.joints, opt_.margin, inf);
  num_collision_rows_ = static_cast<int>(lo.size());
  if (opt_.path_joint_limits) {
    for (int s = 0; s + 1 < T_; ++s)
      for (int k = 1; k < opt_.samples_per_segment; ++k)
        for (int j = 0; j < dof_; ++j) {
          // A joint with a range of a full turn or more cannot be pushed out by the small
          // overshoot of the spline between waypoints that lie inside it by much.
          if (!(r.upper[j] - r.lower[j] < 2 * M_PI)) continue;
          if (joint_mask && !(*joint_mask)[j]) continue;
          limit_rows_.push_back({s, k, j});
          add_row(s, {j}, r.lower[j] + opt_.limit_inset, r.upper[j] - opt_.limit_inset);
        }
  }
  row_start_.push_back(static_cast<int>(rows_.size()));
  lower_ = Eigen::Map<Eigen::VectorXd>(lo.data(), lo.size());
  upper_ = Eigen::Map<Eigen::VectorXd>(hi.data(), hi.size());
}

void PathConstraints::RelaxEndRows(const Eigen::VectorXd& start_clearance,
                                   const Eigen::VectorXd& goal_clearance) {
  const int G = static_cast<int>(groups_.size());
  for (int gi = 0; gi < G; ++gi) {
    double cs = 1e9, cg = 1e9;
    for (int p : groups_[gi].pairs) {
      cs = std::min(cs, start_clearance[p]);
      cg = std::min(cg, goal_clearance[p]);
    }
    // Next to a fixed end that is close to an obstacle the samples are close too, and the
    // soft-min lies up to tau log(samples) below their minimum: allow for both.
    const double allow = opt_.softmin_temperature * std::log(opt_.samples_per_segment) + 1e-3;
    if (cs < opt_.margin + allow) lower_[gi] = std::min(lower_[gi], cs - allow);
    if (cg < opt_.margin + allow)
      lower_[(T_ - 2) * G + gi] = std::min(lower_[(T_ - 2) * G + gi], cg - allow);
  }
}

void PathConstraints::RelaxEndLimitRows(const Eigen::VectorXd& start, const Eigen::VectorXd& goal) {
  for (size_t l = 0; l < limit_rows_.size(); ++l) {
    const LimitRow& lr = limit_rows_[l];
    const int row = num_collision_rows_ + static_cast<int>(l);
    // Near a fixed end that sits on a limit the inset cannot hold: keep the limit itself there.
    const Eigen::VectorXd* q = lr.s == 0 ? &start : (lr.s == T_ - 2 ? &goal : nullptr);
    if (!q) continue;
    lower_[row] = std::min(lower_[row], std::max((*q)[lr.joint], world_.robot.lower[lr.joint]));
    upper_[row] = std::max(upper_[row], std::min((*q)[lr.joint], world_.robot.upper[lr.joint]));
  }
}

std::string PathConstraints::RowName(int r) const {
  if (r < num_collision_rows_) {
    const int G = static_cast<int>(groups_.size());
    const Group& grp = groups_[r % G];
    std::string who = grp.pairs.size() == 1
                          ? world_.PairName(grp.pairs[0])
                          : world_.shape(world_.pairs[grp.pairs[0]][0]).name + " against " +
                                std::to_string(grp.pairs.size()) + " shapes";
    return "segment " + std::to_string(r / G) + ", " + who;
  }
  const LimitRow& l = limit_rows_.at(r - num_collision_rows_);
  return "segment " + std::to_string(l.s) + ", joint " + world_.robot.joint_names[l.joint] +
         " limit between waypoints";
}

void PathConstraints::SoftMin(int s, const Group& grp, double* m, double* sum) const {
  const int P = static_cast<int>(world_.pairs.size());
  const int K = opt_.samples_per_segment;
  const int S = K + 1;
  const double tau = opt_.softmin_temperature;
  *m = opt_.cap_distance;
  for (int k = FirstSample(s); k <= LastSample(s); ++k)
    for (int p : grp.pairs) *m = std::min(*m, cache_.dist[(s * S + k) * P + p]);
  *sum = 0;
  for (int k = FirstSample(s); k <= LastSample(s); ++k)
    for (int p : grp.pairs) *sum += std::exp(-(cache_.dist[(s * S + k) * P + p] - *m) / tau);
}

void PathConstraints::Eval(const Eigen::Ref<const Eigen::MatrixXd>& x, CollisionChecker* checker,
                           Eigen::VectorXd* g, Eigen::VectorXd* jac) const {
  if (x.rows() != dof_ || x.cols() != T_)
    throw std::invalid_argument("PathConstraints::Eval: trajectory size mismatch");
  const int P = static_cast<int>(world_.pairs.size());
  const int K = opt_.samples_per_segment;
  const int S = K + 1;  // samples per segment, both ends included
  if (g) g->resize(num_rows());
  if (jac) jac->setZero(num_nonzeros());
  // Every sample's distances (and gradients), kept for the Hessian at the same x.
  Cache& c = cache_;
  c.x = x;
  c.has_grad = jac != nullptr;
  c.dist.resize((T_ - 1) * S * P);
  c.active.resize((T_ - 1) * S * P);
  c.pd.resize((T_ - 1) * S * P);
  if (jac) c.grad.resize(dof_, (T_ - 1) * S * P);
  c.q.resize(dof_, (T_ - 1) * S);
  if (jac) c.kin.resize((T_ - 1) * S);
  Eigen::VectorXd q(dof_);
  for (int s = 0; s + 1 < T_; ++s)
    for (int k = 0; k <= K; ++k) {
      const SplineWeights sw = PathWeights(T_, s, k / static_cast<double>(K));
      q.setZero();
      for (int i = 0; i < 4; ++i)
        if (sw.index[i] >= 0) q += sw.weight[i] * x.col(sw.index[i]);
      c.q.col(s * S + k) = q;
      if (k == 0 && s > 0) {  // the same path point as the end of the previous segment
        for (int p : used_pairs_) {
          const int id = s * S * P + p, prev = ((s - 1) * S + K) * P + p;
          c.dist[id] = c.dist[prev];
          c.active[id] = c.active[prev];
          c.pd[id] = c.pd[prev];
          if (jac && c.active[id]) c.grad.col(id) = c.grad.col(prev);
        }
        continue;
      }
      checker->SetConfiguration(q);
      if (jac) c.kin[s * S + k] = checker->kinematics();
      for (int p : used_pairs_) {
        const int id = (s * S + k) * P + p;
        const PairDistance d = checker->Distance(p, opt_.cap_distance);
        c.dist[id] = std::min(d.distance, opt_.cap_distance);
        c.active[id] = !d.capped && d.distance < opt_.cap_distance;
        c.pd[id] = d;
        if (jac && c.active[id]) checker->DistanceGradient(p, d, c.grad.col(id));
      }
    }
  // Per (segment, group): a soft-min over the samples k and the group's pairs p,
  //   g = m - tau log sum exp(-(d_kp - m) / tau) <= m = min d_kp,
  // smooth (a hard min switches between samples and stalls the solver) and never above the
  // true minimum, so g >= margin still implies clearance >= margin at every sample.
  const double tau = opt_.softmin_temperature;
  const int G = static_cast<int>(groups_.size());
  for (int s = 0; s + 1 < T_; ++s)
    for (int gi = 0; gi < G; ++gi) {
      const Group& grp = groups_[gi];
      const int row = s * G + gi;
      double m, sum;
      SoftMin(s, grp, &m, &sum);
      if (g) (*g)[row] = m - tau * std::log(sum);
      if (!jac) continue;
      for (int k = FirstSample(s); k <= LastSample(s); ++k) {
        const SplineWeights sw = PathWeights(T_, s, k / static_cast<double>(K));
        for (int p : grp.pairs) {
          const int id = (s * S + k) * P + p;
          if (!c.active[id]) continue;
          const double wk = std::exp(-(c.dist[id] - m) / tau) / sum;
          if (wk < 1e-12) continue;
          int nz = row_start_[row];
          for (int i = 0; i < 4; ++i) {
            const int t = sw.index[i];
            if (t <= 0 || t >= T_ - 1) continue;
            for (int j : grp.joints) (*jac)[nz++] += wk * sw.weight[i] * c.grad(j, id);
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

void PathConstraints::AddHessian(const Eigen::Ref<const Eigen::MatrixXd>& x,
                                 CollisionChecker* checker, const Eigen::VectorXd& lambda,
                                 Eigen::Ref<Eigen::MatrixXd> H) const {
  Cache& c = cache_;
  if (!c.has_grad || c.x.rows() != x.rows() || c.x.cols() != x.cols() || c.x != x)
    Eval(x, checker, nullptr, &jac_scratch_);
  const int P = static_cast<int>(world_.pairs.size());
  const int K = opt_.samples_per_segment;
  const int S = K + 1;
  const int G = static_cast<int>(groups_.size());
  const double tau = opt_.softmin_temperature;
  const RobotModel& r = world_.robot;
  std::vector<double>& w = hess_w_;
  std::vector<int>& ids = hess_ids_;
  for (int s = 0; s + 1 < T_; ++s) {
    // Interior waypoints of the window x[s-1..s+2] and the spline weights of each sample.
    std::vector<SplineWeights>& sw = hess_sw_;
    sw.resize(S);
    for (int k = 0; k <= K; ++k) sw[k] = PathWeights(T_, s, k / static_cast<double>(K));
    // Kinematic curvature n . d^2(c_a - c_b)/dq^2 of every active sample of a row in use, at
    // its nearest core points: forward kinematics once per sample, shared by all its pairs.
    std::vector<Eigen::MatrixXd>& hk = hess_kin_;
    hk.resize(S * P);
    for (int k = FirstSample(s); k <= LastSample(s); ++k) {
      // The sample's kinematics from Eval (k = 0 is the previous segment's last sample).
      const KinematicsData& kin = c.kin[k == 0 && s > 0 ? (s - 1) * S + K : s * S + k];
      for (int gi = 0; gi < G; ++gi) {
        if (lambda[s * G + gi] == 0.0) continue;
        for (int p : groups_[gi].pairs) {
          const int id = (s * S + k) * P + p;
          if (!c.active[id]) continue;
          Eigen::MatrixXd& Hq = hk[k * P + p];
          Hq.setZero(dof_, dof_);
          const PairDistance& d = c.pd[id];
          const auto& pr = world_.pairs[p];
          const Shape& sa = world_.shape(pr[0]);
          kin.AddPointHessian(r, sa.body, d.point_a + sa.CoreRadius() * d.normal, d.normal, 1.0,
                              Hq);
          if (world_.IsArmShape(pr[1])) {
            const Shape& sb = world_.shape(pr[1]);
            kin.AddPointHessian(r, sb.body, d.point_b - sb.CoreRadius() * d.normal, d.normal, -1.0,
                                Hq);
          }
        }
      }
    }
    for (int gi = 0; gi < G; ++gi) {
      const int row = s * G + gi;
      const double lam = lambda[row];
      if (lam == 0.0) continue;
      const Group& grp = groups_[gi];
      double m, sum;
      SoftMin(s, grp, &m, &sum);
      ids.clear();
      w.clear();
      for (int k = FirstSample(s); k <= LastSample(s); ++k)
        for (int p : grp.pairs) {
          const int id = (s * S + k) * P + p;
          if (!c.active[id]) continue;
          const double wk = std::exp(-(c.dist[id] - m) / tau) / sum;
          if (wk < 1e-10) continue;
          ids.push_back(id);
          w.push_back(wk);
        }
      if (ids.empty() || grp.joints.empty()) continue;
      // Row r = softmin_e d_e over its samples e (weights w_e, window gradients G_e =
      // c_e (x) g_e with c_e the spline weights of e's waypoints, g_e the joint gradient):
      //   H_r = sum_e w_e (c_e c_e^T (x) Hq_e) - (1/tau) (sum_e w_e G_e G_e^T - Gbar Gbar^T)
      //       = sum_e w_e c_e c_e^T (x) (Hq_e - g_e g_e^T / tau) + Gbar Gbar^T / tau,
      // added straight into H's J x J blocks (joints 0..J-1: those outside the group carry
      // zeros in g_e and Hq_e).
      const int J = grp.joints.back() + 1;
      int base[4], nw = 0;  // H offset of each interior waypoint of the window
      for (int i = 0; i < 4; ++i) {
        const int t = sw[0].index[i];
        if (t > 0 && t < T_ - 1) base[nw++] = (t - 1) * dof_;
      }
      Eigen::MatrixXd& M = hess_M_;
      Eigen::MatrixXd& gbar = hess_gbar_;  // J x nw: Gbar's block per window waypoint
      gbar.setZero(J, nw);
      for (size_t e = 0; e < ids.size(); ++e) {
        const int id = ids[e];
        const int k = (id / P) % S;
        const int p = id % P;
        double cw[4];
        int ncw = 0;
        for (int i = 0; i < 4; ++i) {
          const int t = sw[k].index[i];
          if (t > 0 && t < T_ - 1) cw[ncw++] = sw[k].weight[i];
        }
        const auto g = c.grad.col(id).head(J);
        M = hk[k * P + p].topLeftCorner(J, J);
        M.noalias() -= (1.0 / tau) * g * g.transpose();
        for (int b = 0; b < ncw; ++b) {
          gbar.col(b) += (w[e] * cw[b]) * g;
          for (int a = 0; a < ncw; ++a)
            H.block(base[a], base[b], J, J) += (lam * w[e] * cw[a] * cw[b]) * M;
        }
      }
      for (int b = 0; b < nw; ++b)
        for (int a = 0; a < nw; ++a)
          H.block(base[a], base[b], J, J).noalias() +=
              (lam / tau) * gbar.col(a) * gbar.col(b).transpose();
    }
  }
}

}  // namespace stylecost
