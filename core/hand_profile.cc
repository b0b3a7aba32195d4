#include "core/hand_profile.h"

#include <cmath>

namespace stylecost {
namespace {

constexpr double kEps = 3e-3, kDelta = 1e-4, kPower = 16;  // Pow16 is x^kPower

// Derivative weights of the cubic Hermite basis at fraction a: v = c[0] p_s + c[1] m_s + c[2]
// p_{s+1} + c[3] m_{s+1} (per segment).
void HermiteVelocity(double a, double c[4]) {
  c[0] = 6 * a * a - 6 * a;
  c[1] = 3 * a * a - 4 * a + 1;
  c[2] = -6 * a * a + 6 * a;
  c[3] = 3 * a * a - 2 * a;
}

// x^16 by squaring (kPower), a fifth of std::pow's time here.
double Pow16(double x) {
  const double x2 = x * x, x4 = x2 * x2, x8 = x4 * x4;
  return x8 * x8;
}

bool HasTangent(const HandProfile& f, int t) { return t >= 1 && t + 1 < f.T; }

}  // namespace

HandProfile MakeHandProfile(const Eigen::Matrix3Xd& p) {
  HandProfile f;
  f.T = static_cast<int>(p.cols());
  const int T = f.T;
  f.m = Eigen::Matrix3Xd::Zero(3, T);
  for (int t = 1; t + 1 < T; ++t) f.m.col(t) = (p.col(t + 1) - p.col(t - 1)) / 2;
  f.n = T >= 2 ? (T - 1) * kProfileSamples + 1 : 1;
  f.v = Eigen::Matrix3Xd::Zero(3, f.n);
  for (int s = 0; s + 1 < T; ++s)
    for (int k = 0; k < kProfileSamples; ++k) {
      double c[4];
      HermiteVelocity(k / static_cast<double>(kProfileSamples), c);
      f.v.col(s * kProfileSamples + k) =
          c[0] * p.col(s) + c[1] * f.m.col(s) + c[2] * p.col(s + 1) + c[3] * f.m.col(s + 1);
    }
  f.u.resize(f.n);
  double sum = Pow16(kDelta);
  for (int i = 0; i < f.n; ++i) {
    f.u[i] = std::sqrt(f.v.col(i).squaredNorm() + kEps * kEps) - kEps;
    sum += Pow16(f.u[i]);
  }
  f.peak = std::pow(sum, 1 / kPower);
  f.r = f.u / f.peak;
  f.mid.resize(f.n);
  for (int i = 0; i < f.n; ++i) {
    const double tau = f.n > 1 ? i / static_cast<double>(f.n - 1) : 0;
    f.mid[i] = tau >= 0.1 && tau <= 0.9;
    f.n_mid += f.mid[i];
  }
  f.jerk = Eigen::Matrix3Xd::Zero(3, std::max(0, T - 1));
  for (int s = 0; s + 1 < T; ++s)
    f.jerk.col(s) = 12 * p.col(s) + 6 * f.m.col(s) - 12 * p.col(s + 1) + 6 * f.m.col(s + 1);
  return f;
}

void HandProfileBackward(const HandProfile& f, const Eigen::Ref<const Eigen::VectorXd>& gr,
                         double gpeak, const Eigen::Ref<const Eigen::Matrix3Xd>& gjerk,
                         Eigen::Matrix3Xd* gp) {
  const int T = f.T;
  if (T < 2) return;
  // r = u / peak; peak = (sum u^p + delta^p)^(1/p), d peak / d u_i = (u_i / peak)^(p-1).
  Eigen::VectorXd gu = gr / f.peak;
  for (int i = 0; i < f.n; ++i) gpeak -= gr[i] * f.u[i] / (f.peak * f.peak);
  for (int i = 0; i < f.n; ++i) {
    const double a = f.u[i] / f.peak;  // (u_i / peak)^(p - 1) = a^16 / a
    if (a > 0) gu[i] += gpeak * Pow16(a) / a;
  }
  Eigen::Matrix3Xd gm = Eigen::Matrix3Xd::Zero(3, T);
  for (int s = 0; s + 1 < T; ++s) {
    for (int k = 0; k < kProfileSamples; ++k) {
      const int i = s * kProfileSamples + k;
      const Eigen::Vector3d gv =
          gu[i] * f.v.col(i) / std::sqrt(f.v.col(i).squaredNorm() + kEps * kEps);
      double c[4];
      HermiteVelocity(k / static_cast<double>(kProfileSamples), c);
      gp->col(s) += c[0] * gv;
      gm.col(s) += c[1] * gv;
      gp->col(s + 1) += c[2] * gv;
      gm.col(s + 1) += c[3] * gv;
    }
    const Eigen::Vector3d gj = gjerk.col(s);
    gp->col(s) += 12 * gj;
    gm.col(s) += 6 * gj;
    gp->col(s + 1) -= 12 * gj;
    gm.col(s + 1) += 6 * gj;
  }
  for (int t = 1; t + 1 < T; ++t) {  // m_t = (p_{t+1} - p_{t-1}) / 2
    gp->col(t + 1) += gm.col(t) / 2;
    gp->col(t - 1) -= gm.col(t) / 2;
  }
}

void LocalRatioJacobian(const HandProfile& f, int i, Eigen::RowVector3d* d0,
                        Eigen::RowVector3d* d1) {
  const int s = i / kProfileSamples, k = i % kProfileSamples;
  d0->setZero();
  d1->setZero();
  if (s + 1 >= f.T) return;  // the last sample, at rest
  double c[4];
  HermiteVelocity(k / static_cast<double>(kProfileSamples), c);
  // v's weight on p_s and p_{s+1}, through the tangents too (m_s = (p_{s+1} - p_{s-1}) / 2,
  // m_{s+1} = (p_{s+2} - p_s) / 2); p_{s-1} and p_{s+2} are left out.
  const double w0 = c[0] - (HasTangent(f, s + 1) ? c[3] / 2 : 0);
  const double w1 = c[2] + (HasTangent(f, s) ? c[1] / 2 : 0);
  const Eigen::RowVector3d du =
      f.v.col(i).transpose() / std::sqrt(f.v.col(i).squaredNorm() + kEps * kEps) / f.peak;
  *d0 = w0 * du;
  *d1 = w1 * du;
}

void LocalJerkJacobian(const HandProfile& f, int s, double* a0, double* a1) {
  *a0 = 12 - (HasTangent(f, s + 1) ? 3 : 0);
  *a1 = -12 + (HasTangent(f, s) ? 3 : 0);
}

}  // namespace stylecost
