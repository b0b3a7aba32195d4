#include "core/motion_descriptors.h"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "core/error.h"
#include "core/hand_profile.h"

namespace stylecost {
namespace {

constexpr double kEps = 1e-4, kSharp = 0.06, kTvEps = 1e-2, kJerkEps = 1e-3;
const double kSlow[] = {0.1, 0.2, 0.3, 0.5, 0.7};
const double kSurge[] = {0.3, 0.5, 0.7};
constexpr int kNSlow = sizeof(kSlow) / sizeof(kSlow[0]),
              kNSurge = sizeof(kSurge) / sizeof(kSurge[0]);
// Indices of the descriptors after the slow fractions and the surges.
constexpr int kTv = kNSlow + kNSurge, kJerk = kTv + 1, kLift = kTv + 2, kUp = kTv + 3,
              kPeak = kTv + 4, kLength = kTv + 5;
static_assert(kLength + 1 == kNumMotionDescriptors, "descriptor layout");

double Sigmoid(double u) {
  const double e = std::exp(-std::abs(u));  // one exp, no overflow
  return u >= 0 ? 1 / (1 + e) : e / (1 + e);
}
// sqrt(d^2 + e^2) - e and its derivative.
double SmoothAbs(double d, double* dd) {
  const double r = std::sqrt(d * d + kTvEps * kTvEps);
  *dd = d / r;
  return r - kTvEps;
}

}  // namespace

const std::vector<std::string>& MotionDescriptorNames() {
  static const std::vector<std::string> names{
      "slow_0.1",   "slow_0.2",    "slow_0.3",   "slow_0.5",        "slow_0.7",
      "surges_0.3", "surges_0.5",  "surges_0.7", "speed_variation", "jerk",
      "lift",       "pointing_up", "peak_speed", "path_length"};
  return names;
}

const Eigen::VectorXd& MotionDescriptorScales() {
  static const Eigen::VectorXd s = [] {
    Eigen::VectorXd v(kNumMotionDescriptors);
    v << 0.05, 0.2, 0.3, 0.3, 0.15, 0.5, 0.5, 0.7, 0.4, 0.15, 0.1, 0.3, 0.08, 0.27;
    return v;
  }();
  return s;
}

namespace {

// The forward pass, kept for the backward one: the profile and the sigmoids of r.
struct DescriptorPass {
  HandProfile f;
  // sigmoid((tau_k - r_i) / sharp) (kNSlow x n), sigmoid((r_i - tau_k) / sharp) (kNSurge x n)
  Eigen::MatrixXd slow, surge;
  Eigen::VectorXd psi;
};

DescriptorPass Forward(const WaypointStates& s) {
  DescriptorPass d;
  Eigen::VectorXd& psi = d.psi;
  psi = Eigen::VectorXd::Zero(kNumMotionDescriptors);
  const int T = s.T();
  if (T < 2) return d;
  d.f = MakeHandProfile(s.position);
  const HandProfile& f = d.f;
  d.slow.resize(kNSlow, f.n);
  d.surge.resize(kNSurge, f.n);
  for (int i = 0; i < f.n; ++i) {
    for (int k = 0; k < kNSlow; ++k) d.slow(k, i) = Sigmoid((kSlow[k] - f.r[i]) / kSharp);
    for (int k = 0; k < kNSurge; ++k) d.surge(k, i) = Sigmoid((f.r[i] - kSurge[k]) / kSharp);
  }
  for (int k = 0; k < kNSlow; ++k) {
    double a = 0;
    for (int i = 0; i < f.n; ++i)
      if (f.mid[i]) a += d.slow(k, i);
    psi[k] = f.n_mid ? a / f.n_mid : 0;
  }
  double dd;
  for (int k = 0; k < kNSurge; ++k) {
    double tv = 0;
    for (int i = 1; i < f.n; ++i) tv += SmoothAbs(d.surge(k, i) - d.surge(k, i - 1), &dd);
    psi[kNSlow + k] = tv / 2;
  }
  for (int i = 1; i < f.n; ++i) psi[kTv] += SmoothAbs(f.r[i] - f.r[i - 1], &dd);
  psi[kJerk] = std::sqrt(f.jerk.colwise().squaredNorm().mean() + kJerkEps * kJerkEps);
  const double z0 = s.position(2, 0), z1 = s.position(2, T - 1);
  for (int t = 0; t < T; ++t) {
    psi[kLift] += (s.position(2, t) - (z0 + t / static_cast<double>(T - 1) * (z1 - z0))) / T;
    psi[kUp] += s.direction(2, t) / T;
  }
  psi[kPeak] = f.peak;
  for (int t = 1; t < T; ++t)
    psi[kLength] +=
        std::sqrt((s.position.col(t) - s.position.col(t - 1)).squaredNorm() + kEps * kEps);
  return d;
}

void Backward(const DescriptorPass& d, const WaypointStates& s,
              const Eigen::Ref<const Eigen::VectorXd>& g, Eigen::Matrix3Xd* dpos,
              Eigen::Matrix3Xd* ddir) {
  const int T = s.T();
  if (T < 2) return;
  const HandProfile& f = d.f;
  Eigen::VectorXd gr = Eigen::VectorXd::Zero(f.n);  // d / d r_i
  for (int k = 0; k < kNSlow; ++k) {
    if (!f.n_mid) break;
    for (int i = 0; i < f.n; ++i) {
      if (!f.mid[i]) continue;
      const double sg = d.slow(k, i);
      gr[i] -= g[k] * sg * (1 - sg) / kSharp / f.n_mid;
    }
  }
  double dd;
  Eigen::VectorXd gs(f.n);
  for (int k = 0; k < kNSurge; ++k) {
    gs.setZero();
    for (int i = 1; i < f.n; ++i) {
      SmoothAbs(d.surge(k, i) - d.surge(k, i - 1), &dd);
      gs[i] += g[kNSlow + k] / 2 * dd;
      gs[i - 1] -= g[kNSlow + k] / 2 * dd;
    }
    for (int i = 0; i < f.n; ++i) {
      const double sg = d.surge(k, i);
      gr[i] += gs[i] * sg * (1 - sg) / kSharp;
    }
  }
  for (int i = 1; i < f.n; ++i) {
    SmoothAbs(f.r[i] - f.r[i - 1], &dd);
    gr[i] += g[kTv] * dd;
    gr[i - 1] -= g[kTv] * dd;
  }
  // Jerk: sqrt(mean over segments of ||jerk_s||^2 + eps^2).
  const double rms = std::sqrt(f.jerk.colwise().squaredNorm().mean() + kJerkEps * kJerkEps);
  const Eigen::Matrix3Xd gjerk = g[kJerk] * f.jerk / ((T - 1) * rms);
  Eigen::Matrix3Xd gp = Eigen::Matrix3Xd::Zero(3, T);
  HandProfileBackward(f, gr, g[kPeak], gjerk, &gp);
  // Lift and pointing up.
  for (int t = 0; t < T; ++t) {
    const double a = t / static_cast<double>(T - 1);
    gp(2, t) += g[kLift] / T;
    gp(2, 0) -= g[kLift] / T * (1 - a);
    gp(2, T - 1) -= g[kLift] / T * a;
    (*ddir)(2, t) += g[kUp] / T;
  }
  for (int t = 1; t < T; ++t) {
    const Eigen::Vector3d d = s.position.col(t) - s.position.col(t - 1);
    const Eigen::Vector3d gd = g[kLength] * d / std::sqrt(d.squaredNorm() + kEps * kEps);
    gp.col(t) += gd;
    gp.col(t - 1) -= gd;
  }
  *dpos += gp;
}

}  // namespace

Eigen::VectorXd MotionDescriptors(const WaypointStates& s) { return Forward(s).psi; }

void MotionDescriptorsBackward(const WaypointStates& s, const Eigen::Ref<const Eigen::VectorXd>& g,
                               Eigen::Matrix3Xd* dpos, Eigen::Matrix3Xd* ddir) {
  Backward(Forward(s), s, g, dpos, ddir);
}

MotionDescriptorCost::MotionDescriptorCost(std::shared_ptr<const RobotModel> robot,
                                           Eigen::VectorXd weights, Eigen::VectorXd mean,
                                           Eigen::VectorXd scale)
    : robot_(std::move(robot)),
      w_(std::move(weights)),
      mean_(std::move(mean)),
      scale_(std::move(scale)) {
  const std::string n = std::to_string(kNumMotionDescriptors);
  if (w_.size() != kNumMotionDescriptors || mean_.size() != kNumMotionDescriptors ||
      scale_.size() != kNumMotionDescriptors)
    throw InputError("trajectory cost: weights, mean and scale need " + n + " entries each");
  if (!w_.allFinite() || !mean_.allFinite() || !scale_.allFinite() || !(scale_.array() > 0).all())
    throw InputError("trajectory cost: weights and mean must be finite, scales positive");
}

Eigen::VectorXd StandardizedDescriptors(const Eigen::VectorXd& psi, const Eigen::VectorXd& mean,
                                        const Eigen::VectorXd& scale) {
  const Eigen::ArrayXd z = (psi - mean).cwiseQuotient(scale).array() / kDescriptorClip;
  return (kDescriptorClip * z.tanh()).matrix();
}

Eigen::VectorXd MotionDescriptorCost::Standardized(const WaypointStates& s) const {
  return StandardizedDescriptors(MotionDescriptors(s), mean_, scale_);
}

namespace {
// d (w^T z) / d position (3 T, column-major) at states s, directions held.
Eigen::VectorXd PositionGradient(const WaypointStates& s, const Eigen::VectorXd& w,
                                 const Eigen::VectorXd& mean, const Eigen::VectorXd& scale) {
  const DescriptorPass d = Forward(s);
  const Eigen::VectorXd z = StandardizedDescriptors(d.psi, mean, scale);
  const Eigen::ArrayXd th = z.array() / kDescriptorClip;
  const Eigen::VectorXd gz = (w.array() * (1 - th.square()) / scale.array()).matrix();
  Eigen::Matrix3Xd dpos = Eigen::Matrix3Xd::Zero(3, s.T()), ddir = Eigen::Matrix3Xd::Zero(3, s.T());
  Backward(d, s, gz, &dpos, &ddir);
  return Eigen::Map<const Eigen::VectorXd>(dpos.data(), dpos.size());
}
}  // namespace

Eigen::MatrixXd DescriptorPositionHessian(const WaypointStates& s, const Eigen::VectorXd& w,
                                          const Eigen::VectorXd& mean, const Eigen::VectorXd& scale,
                                          bool psd) {
  const int m = 3 * s.T();
  const Eigen::VectorXd g0 = PositionGradient(s, w, mean, scale);
  Eigen::MatrixXd H(m, m);
  WaypointStates sh = s;
  constexpr double h = 1e-6;  // m
  for (int i = 0; i < m; ++i) {
    sh.position.data()[i] += h;
    H.col(i) = (PositionGradient(sh, w, mean, scale) - g0) / h;
    sh.position.data()[i] = s.position.data()[i];
  }
  H = 0.5 * (H + H.transpose()).eval();
  return psd ? PsdPart(H) : H;
}

double MotionDescriptorCost::DoEval(const Eigen::Ref<const Eigen::MatrixXd>& x,
                                    Eigen::MatrixXd* grad) const {
  std::vector<KinematicsData> kin;
  const WaypointStates s = KinematicStates(*robot_, x, grad ? &kin : nullptr);
  const DescriptorPass d = Forward(s);
  const Eigen::VectorXd z = StandardizedDescriptors(d.psi, mean_, scale_);
  const double c = w_.dot(z);
  if (!grad) return c;
  const int T = s.T();
  // dz / dpsi = (1 - tanh^2) / scale.
  const Eigen::ArrayXd th = z.array() / kDescriptorClip;
  const Eigen::VectorXd gz = (w_.array() * (1 - th.square()) / scale_.array()).matrix();
  Eigen::Matrix3Xd dpos = Eigen::Matrix3Xd::Zero(3, T), ddir = Eigen::Matrix3Xd::Zero(3, T);
  Backward(d, s, gz, &dpos, &ddir);
  const FeatureGeometry g = MakeFeatureGeometry(*robot_, s, std::move(kin));
  for (int t = 0; t < T; ++t)
    grad->col(t) += g.Jp[t].transpose() * dpos.col(t) + g.Jd[t].transpose() * ddir.col(t);
  return c;
}

}  // namespace stylecost

namespace stylecost {

void MotionDescriptorCost::DoAddHessian(const Eigen::Ref<const Eigen::MatrixXd>& x, double weight,
                                        BlockTridiagonal* H) const {
  SsdCost().AddHessian(x, weight * kDescriptorMetric, H);
}

void MotionDescriptorCost::DoAddDenseHessian(const Eigen::Ref<const Eigen::MatrixXd>& x,
                                             double weight, Eigen::MatrixXd* H) const {
  std::vector<KinematicsData> kin;
  const WaypointStates s = KinematicStates(*robot_, x, &kin);
  const int T = s.T(), D = s.D();
  const Eigen::MatrixXd Hp = DescriptorPositionHessian(s, w_, mean_, scale_, /*psd=*/true);
  // Through forward kinematics (Gauss-Newton: the kinematics' own curvature left out).
  const FeatureGeometry g = MakeFeatureGeometry(*robot_, s, std::move(kin));
  for (int t = 0; t < T; ++t)
    for (int u = 0; u < T; ++u)
      H->block(t * D, u * D, D, D) +=
          weight * g.Jp[t].transpose() * Hp.block(3 * t, 3 * u, 3, 3) * g.Jp[u];
}

}  // namespace stylecost
