#include "core/motion_context.h"

#include <cmath>

namespace stylecost {
namespace {

constexpr double kEps = 1e-3;    // smoothing of a step's length near a standstill (m, rad)
constexpr double kDelta = 1e-4;  // floor of the normalizers (m, rad)
constexpr double kPower = 10;    // the smooth maximum's p-norm

// Smoothed length of d and its derivative d length / d d.
template <class V>
double SmoothLength(const V& d, V* dir) {
  const double r = std::sqrt(d.squaredNorm() + kEps * kEps);
  *dir = d / r;
  return r - kEps;
}

// Peak p-norm: (sum_k v_k^p + delta^p)^(1/p) over k = 1 .. T - 1.
double Peak(const Eigen::VectorXd& v) {
  double s = std::pow(kDelta, kPower);
  for (int k = 1; k < v.size(); ++k) s += std::pow(v[k], kPower);
  return std::pow(s, 1 / kPower);
}

// d peak / d v_k = v_k^(p-1) / peak^(p-1).
double PeakDerivative(double v, double peak) { return std::pow(v / peak, kPower - 1); }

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
    c.hand[t] = SmoothLength<Eigen::Vector3d>(s.position.col(t) - s.position.col(t - 1), &u);
    c.hand_dir.col(t) = u;
    Eigen::VectorXd w;
    c.joint[t] = SmoothLength<Eigen::VectorXd>(s.q.col(t) - s.q.col(t - 1), &w);
    c.joint_dir.col(t) = w;
  }
  const int n = std::max(1, T - 1);
  c.hand_peak = Peak(c.hand);
  c.joint_peak = Peak(c.joint);
  c.hand_mean = c.hand.sum() / n + kDelta;
  c.joint_mean = c.joint.sum() / n + kDelta;
  c.length = c.hand.sum() + kDelta;
  double done = 0;
  for (int t = 0; t < T; ++t) {
    done += c.hand[t];
    auto v = c.values.col(t);
    v[0] = c.hand[t];
    v[1] = c.joint[t];
    v[2] = c.hand[t] / c.hand_peak;
    v[3] = c.hand[t] / c.hand_mean;
    v[4] = c.joint[t] / c.joint_peak;
    v[5] = c.joint[t] / c.joint_mean;
    v[6] = done / c.length;
    v[7] = t >= 1 ? c.hand[t - 1] / c.hand_peak : 0.0;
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
  const int n = T - 1;
  const double Ph = c.hand_peak, Mh = c.hand_mean, Pj = c.joint_peak, Mj = c.joint_mean;
  const double L = c.length;
  Eigen::VectorXd gh = Eigen::VectorXd::Zero(T), gj = Eigen::VectorXd::Zero(T);
  double gPh = 0, gMh = 0, gPj = 0, gMj = 0, gL = 0, done = 0;
  for (int t = 0; t < T; ++t) {
    const double h = c.hand[t], j = c.joint[t];
    done += h;
    gh[t] += G(0, t) + G(2, t) / Ph + G(3, t) / Mh;
    gj[t] += G(1, t) + G(4, t) / Pj + G(5, t) / Mj;
    gPh -= G(2, t) * h / (Ph * Ph);
    gMh -= G(3, t) * h / (Mh * Mh);
    gPj -= G(4, t) * j / (Pj * Pj);
    gMj -= G(5, t) * j / (Mj * Mj);
    gL -= G(6, t) * done / (L * L);
    if (t >= 1) {
      gh[t - 1] += G(7, t) / Ph;
      gPh -= G(7, t) * c.hand[t - 1] / (Ph * Ph);
    }
  }
  // Path fraction: d (h_1 + .. + h_t) / d h_k = [k <= t]: a suffix sum of G(6, .) / L.
  double suffix = 0;
  for (int k = T - 1; k >= 1; --k) {
    suffix += G(6, k);
    gh[k] += suffix / L;
  }
  for (int k = 1; k < T; ++k) {
    gh[k] += gPh * PeakDerivative(c.hand[k], Ph) + gMh / n + gL;
    gj[k] += gPj * PeakDerivative(c.joint[k], Pj) + gMj / n;
  }
  for (int k = 1; k < T; ++k) {
    const Eigen::Vector3d a = gh[k] * c.hand_dir.col(k);
    dpos->col(k) += a;
    dpos->col(k - 1) -= a;
    const Eigen::VectorXd b = gj[k] * c.joint_dir.col(k);
    dq->col(k) += b;
    dq->col(k - 1) -= b;
  }
}

LocalMotionJacobian LocalMotionJacobians(const MotionContext& c, int t) {
  const int D = static_cast<int>(c.joint_dir.rows());
  LocalMotionJacobian J;
  for (int k = 0; k < 2; ++k) {
    J.dp[k] = Eigen::MatrixXd::Zero(kMotionContextSize, 3);
    J.dq[k] = Eigen::MatrixXd::Zero(kMotionContextSize, D);
  }
  if (t < 1) return J;
  // Through h_t and j_t (d / d p_t = u_t, d / d p_{t-1} = -u_t).
  Eigen::VectorXd wh = Eigen::VectorXd::Zero(kMotionContextSize);
  Eigen::VectorXd wj = Eigen::VectorXd::Zero(kMotionContextSize);
  wh[0] = 1;
  wh[2] = 1 / c.hand_peak;
  wh[3] = 1 / c.hand_mean;
  wh[6] = 1 / c.length;
  wj[1] = 1;
  wj[4] = 1 / c.joint_peak;
  wj[5] = 1 / c.joint_mean;
  const Eigen::RowVector3d u = c.hand_dir.col(t).transpose();
  const Eigen::RowVectorXd w = c.joint_dir.col(t).transpose();
  J.dp[0] = wh * u;
  J.dp[1] = -wh * u;
  J.dq[0] = wj * w;
  J.dq[1] = -wj * w;
  // Through h_{t-1}'s dependence on p_{t-1} (rows 6 and 7).
  if (t >= 2) {
    const Eigen::RowVector3d up = c.hand_dir.col(t - 1).transpose();
    J.dp[1].row(6) += up / c.length;
    J.dp[1].row(7) += up / c.hand_peak;
  }
  return J;
}

}  // namespace stylecost
