#include "core/motion_context.h"

#include <cmath>

namespace stylecost {
namespace {

constexpr double kEps = 1e-3;    // smoothing of a step's length near a standstill (m, rad)
constexpr double kDelta = 1e-4;  // floor of the path length (m)
constexpr double kJerkEps = 1e-4;
constexpr int kRatioAt[4] = {0, kProfileSamples / 4, kProfileSamples / 2, 3 * kProfileSamples / 4};

// Smoothed length of d and its derivative d length / d d.
template <class V>
double SmoothLength(const V& d, V* dir, double eps) {
  const double r = std::sqrt(d.squaredNorm() + eps * eps);
  *dir = d / r;
  return r - eps;
}

}  // namespace

MotionContext ComputeMotionContext(const WaypointStates& s) {
  const int T = s.T(), D = s.D();
  MotionContext c;
  c.values = Eigen::MatrixXd::Zero(kMotionContextSize, T);
  c.hand = Eigen::VectorXd::Zero(T);
  c.joint = Eigen::VectorXd::Zero(T);
  c.hand_dir = Eigen::Matrix3Xd::Zero(3, T);
  c.joint_dir = Eigen::MatrixXd::Zero(D, T);
  for (int t = 1; t < T; ++t) {
    Eigen::Vector3d u;
    c.hand[t] = SmoothLength<Eigen::Vector3d>(s.position.col(t) - s.position.col(t - 1), &u, kEps);
    c.hand_dir.col(t) = u;
    Eigen::VectorXd w;
    c.joint[t] = SmoothLength<Eigen::VectorXd>(s.q.col(t) - s.q.col(t - 1), &w, kEps);
    c.joint_dir.col(t) = w;
  }
  c.length = c.hand.sum() + kDelta;
  c.profile = MakeHandProfile(s.position);
  double done = 0;
  for (int t = 1; t < T; ++t) {
    done += c.hand[t];
    auto v = c.values.col(t);
    v[0] = c.hand[t];
    v[1] = c.joint[t];
    for (int k = 0; k < 4; ++k) v[2 + k] = c.profile.r[(t - 1) * kProfileSamples + kRatioAt[k]];
    v[6] = done / c.length;
    v[7] = std::sqrt(c.profile.jerk.col(t - 1).squaredNorm() + kJerkEps * kJerkEps) - kJerkEps;
  }
  return c;
}

Eigen::MatrixXd MotionContextValues(const WaypointStates& s) {
  return ComputeMotionContext(s).values;
}

void MotionContextBackward(const MotionContext& c, const Eigen::Ref<const Eigen::MatrixXd>& G,
                           Eigen::Matrix3Xd* dpos, Eigen::MatrixXd* dq) {
  const int T = static_cast<int>(c.hand.size());
  if (T < 2) return;
  const double L = c.length;
  Eigen::VectorXd gh = Eigen::VectorXd::Zero(T);
  Eigen::VectorXd gr = Eigen::VectorXd::Zero(c.profile.n);
  Eigen::Matrix3Xd gjerk = Eigen::Matrix3Xd::Zero(3, T - 1);
  double gL = 0, done = 0;
  for (int t = 1; t < T; ++t) {
    done += c.hand[t];
    gh[t] += G(0, t);
    dq->col(t) += G(1, t) * c.joint_dir.col(t);
    dq->col(t - 1) -= G(1, t) * c.joint_dir.col(t);
    for (int k = 0; k < 4; ++k) gr[(t - 1) * kProfileSamples + kRatioAt[k]] += G(2 + k, t);
    gL -= G(6, t) * done / (L * L);
    const Eigen::Vector3d j = c.profile.jerk.col(t - 1);
    gjerk.col(t - 1) += G(7, t) * j / std::sqrt(j.squaredNorm() + kJerkEps * kJerkEps);
  }
  // Path fraction: d (h_1 + .. + h_t) / d h_k = [k <= t]: a suffix sum of G(6, .) / L.
  double suffix = 0;
  for (int k = T - 1; k >= 1; --k) {
    suffix += G(6, k);
    gh[k] += suffix / L + gL;
  }
  for (int k = 1; k < T; ++k) {
    const Eigen::Vector3d a = gh[k] * c.hand_dir.col(k);
    dpos->col(k) += a;
    dpos->col(k - 1) -= a;
  }
  HandProfileBackward(c.profile, gr, 0, gjerk, dpos);
}

LocalMotionJacobian LocalMotionJacobians(const MotionContext& c, int t) {
  const int D = static_cast<int>(c.joint_dir.rows());
  LocalMotionJacobian J;
  for (int k = 0; k < 2; ++k) {
    J.dp[k] = Eigen::MatrixXd::Zero(kMotionContextSize, 3);
    J.dq[k] = Eigen::MatrixXd::Zero(kMotionContextSize, D);
  }
  if (t < 1) return J;
  const Eigen::RowVector3d u = c.hand_dir.col(t).transpose();
  const Eigen::RowVectorXd w = c.joint_dir.col(t).transpose();
  J.dp[0].row(0) = u;
  J.dp[1].row(0) = -u;
  J.dp[0].row(6) = u / c.length;
  J.dp[1].row(6) = -u / c.length;
  if (t >= 2) J.dp[1].row(6) += c.hand_dir.col(t - 1).transpose() / c.length;
  J.dq[0].row(1) = w;
  J.dq[1].row(1) = -w;
  for (int k = 0; k < 4; ++k) {
    Eigen::RowVector3d d0, d1;
    LocalRatioJacobian(c.profile, (t - 1) * kProfileSamples + kRatioAt[k], &d0, &d1);
    J.dp[1].row(2 + k) = d0;
    J.dp[0].row(2 + k) = d1;
  }
  double a0, a1;
  LocalJerkJacobian(c.profile, t - 1, &a0, &a1);
  const Eigen::Vector3d j = c.profile.jerk.col(t - 1);
  const Eigen::RowVector3d dn = j.transpose() / std::sqrt(j.squaredNorm() + kJerkEps * kJerkEps);
  J.dp[1].row(7) = a0 * dn;
  J.dp[0].row(7) = a1 * dn;
  return J;
}

}  // namespace stylecost
