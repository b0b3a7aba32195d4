#include "core/motion_descriptors.h"

#include <cmath>

#include "core/error.h"

namespace stylecost {
namespace {

constexpr int kSamples = 8;  // per segment
constexpr double kEps = 1e-4, kDelta = 1e-4, kPower = 16, kSharp = 0.02, kTvEps = 1e-3;
const double kSlow[] = {0.1, 0.2, 0.3, 0.5, 0.7};
const double kSurge[] = {0.3, 0.5, 0.7};

double Sigmoid(double u) { return u >= 0 ? 1 / (1 + std::exp(-u)) : std::exp(u) / (1 + std::exp(u)); }
// sqrt(d^2 + e^2) - e and its derivative.
double SmoothAbs(double d, double* dd) {
  const double r = std::sqrt(d * d + kTvEps * kTvEps);
  *dd = d / r;
  return r - kTvEps;
}

// Derivative weights of the cubic Hermite basis at fraction a: v = c[0] p_s + c[1] m_s + c[2]
// p_{s+1} + c[3] m_{s+1} (per segment).
void HermiteVelocity(double a, double c[4]) {
  c[0] = 6 * a * a - 6 * a;
  c[1] = 3 * a * a - 4 * a + 1;
  c[2] = -6 * a * a + 6 * a;
  c[3] = 3 * a * a - 2 * a;
}

struct Profile {
  int T = 0, n = 0;  // waypoints, samples
  Eigen::Matrix3Xd m;  // tangents
  Eigen::Matrix3Xd v;  // sample velocities
  Eigen::VectorXd u, r;
  std::vector<bool> mid;
  int n_mid = 0;
  double peak = 0;
  Eigen::Matrix3Xd jerk;  // per segment
};

Profile MakeProfile(const Eigen::Matrix3Xd& p) {
  Profile f;
  f.T = static_cast<int>(p.cols());
  const int T = f.T;
  f.m = Eigen::Matrix3Xd::Zero(3, T);
  for (int t = 1; t + 1 < T; ++t) f.m.col(t) = (p.col(t + 1) - p.col(t - 1)) / 2;
  f.n = T >= 2 ? (T - 1) * kSamples + 1 : 1;
  f.v = Eigen::Matrix3Xd::Zero(3, f.n);
  for (int s = 0; s + 1 < T; ++s)
    for (int k = 0; k < kSamples; ++k) {
      double c[4];
      HermiteVelocity(k / static_cast<double>(kSamples), c);
      f.v.col(s * kSamples + k) =
          c[0] * p.col(s) + c[1] * f.m.col(s) + c[2] * p.col(s + 1) + c[3] * f.m.col(s + 1);
    }
  f.u.resize(f.n);
  double sum = std::pow(kDelta, kPower);
  for (int i = 0; i < f.n; ++i) {
    f.u[i] = std::sqrt(f.v.col(i).squaredNorm() + kEps * kEps) - kEps;
    sum += std::pow(f.u[i], kPower);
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

}  // namespace

const std::vector<std::string>& MotionDescriptorNames() {
  static const std::vector<std::string> names{
      "slow_0.1",  "slow_0.2",  "slow_0.3", "slow_0.5", "slow_0.7",    "surges_0.3",  "surges_0.5",
      "surges_0.7", "speed_variation", "jerk", "lift", "pointing_up", "peak_speed", "path_length"};
  return names;
}

Eigen::VectorXd MotionDescriptors(const WaypointStates& s) {
  Eigen::VectorXd psi = Eigen::VectorXd::Zero(kNumMotionDescriptors);
  const int T = s.T();
  if (T < 2) return psi;
  const Profile f = MakeProfile(s.position);
  for (int k = 0; k < 5; ++k) {
    double a = 0;
    for (int i = 0; i < f.n; ++i)
      if (f.mid[i]) a += Sigmoid((kSlow[k] - f.r[i]) / kSharp);
    psi[k] = f.n_mid ? a / f.n_mid : 0;
  }
  double dd;
  for (int k = 0; k < 3; ++k) {
    double tv = 0, prev = Sigmoid((f.r[0] - kSurge[k]) / kSharp);
    for (int i = 1; i < f.n; ++i) {
      const double cur = Sigmoid((f.r[i] - kSurge[k]) / kSharp);
      tv += SmoothAbs(cur - prev, &dd);
      prev = cur;
    }
    psi[5 + k] = tv / 2;
  }
  for (int i = 1; i < f.n; ++i) psi[8] += SmoothAbs(f.r[i] - f.r[i - 1], &dd);
  psi[9] = f.jerk.colwise().squaredNorm().mean();
  const double z0 = s.position(2, 0), z1 = s.position(2, T - 1);
  for (int t = 0; t < T; ++t) {
    psi[10] += (s.position(2, t) - (z0 + t / static_cast<double>(T - 1) * (z1 - z0))) / T;
    psi[11] += s.direction(2, t) / T;
  }
  psi[12] = f.peak;
  for (int t = 1; t < T; ++t)
    psi[13] += std::sqrt((s.position.col(t) - s.position.col(t - 1)).squaredNorm() + kEps * kEps);
  return psi;
}

void MotionDescriptorsBackward(const WaypointStates& s, const Eigen::Ref<const Eigen::VectorXd>& g,
                               Eigen::Matrix3Xd* dpos, Eigen::Matrix3Xd* ddir) {
  const int T = s.T();
  if (T < 2) return;
  const Profile f = MakeProfile(s.position);
  Eigen::VectorXd gr = Eigen::VectorXd::Zero(f.n);  // d / d r_i
  for (int k = 0; k < 5; ++k) {
    if (!f.n_mid) break;
    for (int i = 0; i < f.n; ++i) {
      if (!f.mid[i]) continue;
      const double sg = Sigmoid((kSlow[k] - f.r[i]) / kSharp);
      gr[i] -= g[k] * sg * (1 - sg) / kSharp / f.n_mid;
    }
  }
  double dd;
  for (int k = 0; k < 3; ++k) {
    std::vector<double> sg(f.n);
    for (int i = 0; i < f.n; ++i) sg[i] = Sigmoid((f.r[i] - kSurge[k]) / kSharp);
    Eigen::VectorXd gs = Eigen::VectorXd::Zero(f.n);
    for (int i = 1; i < f.n; ++i) {
      SmoothAbs(sg[i] - sg[i - 1], &dd);
      gs[i] += g[5 + k] / 2 * dd;
      gs[i - 1] -= g[5 + k] / 2 * dd;
    }
    for (int i = 0; i < f.n; ++i) gr[i] += gs[i] * sg[i] * (1 - sg[i]) / kSharp;
  }
  for (int i = 1; i < f.n; ++i) {
    SmoothAbs(f.r[i] - f.r[i - 1], &dd);
    gr[i] += g[8] * dd;
    gr[i - 1] -= g[8] * dd;
  }
  // r = u / peak; peak = (sum u^p + delta^p)^(1/p).
  double gpeak = g[12];
  Eigen::VectorXd gu = gr / f.peak;
  for (int i = 0; i < f.n; ++i) gpeak -= gr[i] * f.u[i] / (f.peak * f.peak);
  for (int i = 0; i < f.n; ++i) gu[i] += gpeak * std::pow(f.u[i] / f.peak, kPower - 1);
  // u_i -> v_i -> p, m.
  Eigen::Matrix3Xd gp = Eigen::Matrix3Xd::Zero(3, T), gm = Eigen::Matrix3Xd::Zero(3, T);
  for (int sgm = 0; sgm + 1 < T; ++sgm)
    for (int k = 0; k < kSamples; ++k) {
      const int i = sgm * kSamples + k;
      const Eigen::Vector3d gv =
          gu[i] * f.v.col(i) / std::sqrt(f.v.col(i).squaredNorm() + kEps * kEps);
      double c[4];
      HermiteVelocity(k / static_cast<double>(kSamples), c);
      gp.col(sgm) += c[0] * gv;
      gm.col(sgm) += c[1] * gv;
      gp.col(sgm + 1) += c[2] * gv;
      gm.col(sgm + 1) += c[3] * gv;
    }
  // Jerk: mean over segments of ||12 p_s + 6 m_s - 12 p_{s+1} + 6 m_{s+1}||^2.
  for (int sgm = 0; sgm + 1 < T; ++sgm) {
    const Eigen::Vector3d gj = g[9] * 2 * f.jerk.col(sgm) / (T - 1);
    gp.col(sgm) += 12 * gj;
    gm.col(sgm) += 6 * gj;
    gp.col(sgm + 1) -= 12 * gj;
    gm.col(sgm + 1) += 6 * gj;
  }
  for (int t = 1; t + 1 < T; ++t) {  // m_t = (p_{t+1} - p_{t-1}) / 2
    gp.col(t + 1) += gm.col(t) / 2;
    gp.col(t - 1) -= gm.col(t) / 2;
  }
  // Lift and pointing up.
  for (int t = 0; t < T; ++t) {
    const double a = t / static_cast<double>(T - 1);
    gp(2, t) += g[10] / T;
    gp(2, 0) -= g[10] / T * (1 - a);
    gp(2, T - 1) -= g[10] / T * a;
    (*ddir)(2, t) += g[11] / T;
  }
  for (int t = 1; t < T; ++t) {
    const Eigen::Vector3d d = s.position.col(t) - s.position.col(t - 1);
    const Eigen::Vector3d gd = g[13] * d / std::sqrt(d.squaredNorm() + kEps * kEps);
    gp.col(t) += gd;
    gp.col(t - 1) -= gd;
  }
  *dpos += gp;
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
  if (!w_.allFinite() || !mean_.allFinite() || !scale_.allFinite() ||
      !(scale_.array() > 0).all())
    throw InputError("trajectory cost: weights and mean must be finite, scales positive");
}

Eigen::VectorXd MotionDescriptorCost::Standardized(const WaypointStates& s) const {
  return (MotionDescriptors(s) - mean_).cwiseQuotient(scale_);
}

double MotionDescriptorCost::DoEval(const Eigen::Ref<const Eigen::MatrixXd>& x,
                                    Eigen::MatrixXd* grad) const {
  std::vector<KinematicsData> kin;
  const WaypointStates s = KinematicStates(*robot_, x, grad ? &kin : nullptr);
  const double c = Value(s);
  if (!grad) return c;
  const int T = s.T();
  Eigen::Matrix3Xd dpos = Eigen::Matrix3Xd::Zero(3, T), ddir = Eigen::Matrix3Xd::Zero(3, T);
  MotionDescriptorsBackward(s, w_.cwiseQuotient(scale_), &dpos, &ddir);
  const FeatureGeometry g = MakeFeatureGeometry(*robot_, s, std::move(kin));
  for (int t = 0; t < T; ++t)
    grad->col(t) += g.Jp[t].transpose() * dpos.col(t) + g.Jd[t].transpose() * ddir.col(t);
  return c;
}

}  // namespace stylecost
