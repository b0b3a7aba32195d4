#include "core/style_features.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/error.h"

namespace stylecost {

WaypointStates KinematicStates(const RobotModel& robot, const Eigen::Ref<const Eigen::MatrixXd>& x,
                               std::vector<KinematicsData>* kin) {
  WaypointStates s;
  const int T = static_cast<int>(x.cols());
  s.q = x;
  s.position.resize(3, T);
  s.direction.resize(3, T);
  s.base = robot.base_position;
  KinematicsData one;
  if (kin) kin->resize(T);
  for (int t = 0; t < T; ++t) {
    KinematicsData& k = kin ? (*kin)[t] : one;
    k.Compute(robot, x.col(t));
    const Eigen::Isometry3d X = k.EePose(robot);
    s.position.col(t) = X.translation();
    s.direction.col(t) = X.linear().col(2);
  }
  return s;
}

WaypointStates RotateAboutBase(const WaypointStates& s, double theta, int base_joint) {
  WaypointStates r = s;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (int t = 0; t < s.T(); ++t) {
    r.position.col(t) = s.base + R * (s.position.col(t) - s.base);
    r.direction.col(t) = R * s.direction.col(t);
  }
  if (base_joint >= 0 && base_joint < s.D()) r.q.row(base_joint).array() += theta;
  return r;
}

FeatureGeometry MakeFeatureGeometry(const RobotModel& robot, const WaypointStates& s,
                                    std::vector<KinematicsData> kin) {
  FeatureGeometry g;
  g.robot = &robot;
  g.states = &s;
  const int T = s.T(), D = s.D();
  const bool have_kin = static_cast<int>(kin.size()) == T;
  g.kin = std::move(kin);
  g.kin.resize(T);
  g.Jp.assign(T, Eigen::MatrixXd::Zero(3, D));
  g.Jd.assign(T, Eigen::MatrixXd::Zero(3, D));
  Eigen::MatrixXd Jtip(3, D);
  for (int t = 0; t < T; ++t) {
    if (!have_kin) g.kin[t].Compute(robot, s.q.col(t));
    const Eigen::Vector3d p = s.position.col(t);
    g.kin[t].PointJacobian(robot, robot.ee_body, p, g.Jp[t]);
    g.kin[t].PointJacobian(robot, robot.ee_body, p + s.direction.col(t), Jtip);
    g.Jd[t] = Jtip - g.Jp[t];
  }
  return g;
}

void FeatureGeometry::AddPositionHessian(int t, const Eigen::Vector3d& n, double scale,
                                         Eigen::Ref<Eigen::MatrixXd> H) const {
  kin[t].AddPointHessian(*robot, robot->ee_body, states->position.col(t), n, scale, H);
}

void FeatureGeometry::AddDirectionHessian(int t, const Eigen::Vector3d& n, double scale,
                                          Eigen::Ref<Eigen::MatrixXd> H) const {
  const Eigen::Vector3d p = states->position.col(t);
  kin[t].AddPointHessian(*robot, robot->ee_body, p + states->direction.col(t), n, scale, H);
  kin[t].AddPointHessian(*robot, robot->ee_body, p, n, -scale, H);
}

namespace {

// Mean horizontal distance from the base, m.
class RadiusFeature final : public Feature {
 public:
  std::string name() const override { return "radius"; }
  int Size(int) const override { return 1; }
  void Values(const WaypointStates& s, Eigen::Ref<Eigen::VectorXd> out) const override {
    double sum = 0;
    for (int t = 0; t < s.T(); ++t) sum += (s.position.col(t) - s.base).head<2>().norm();
    out[0] = sum / s.T();
  }
  void AddDerivatives(const FeatureGeometry& g, const Eigen::Ref<const Eigen::VectorXd>& w,
                      Eigen::MatrixXd* grad, BlockTridiagonal* H) const override {
    const WaypointStates& s = *g.states;
    const double c = w[0] / s.T();
    for (int t = 0; t < s.T(); ++t) {
      const Eigen::Vector2d d = (s.position.col(t) - s.base).head<2>();
      const double r = d.norm();
      if (r < 1e-9) continue;  // on the base axis: not differentiable, zero subgradient
      const Eigen::Vector2d u = d / r;
      const Eigen::MatrixXd Jxy = g.Jp[t].topRows(2);
      if (grad) grad->col(t) += c * Jxy.transpose() * u;
      if (H) {
        const Eigen::Matrix2d P = (Eigen::Matrix2d::Identity() - u * u.transpose()) / r;
        H->diag[t] += c * Jxy.transpose() * P * Jxy;
        g.AddPositionHessian(t, Eigen::Vector3d(u.x(), u.y(), 0), c, H->diag[t]);
      }
    }
  }
};

// Mean height above the base, m.
class HeightFeature final : public Feature {
 public:
  std::string name() const override { return "height"; }
  int Size(int) const override { return 1; }
  void Values(const WaypointStates& s, Eigen::Ref<Eigen::VectorXd> out) const override {
    out[0] = s.position.row(2).mean() - s.base.z();
  }
  void AddDerivatives(const FeatureGeometry& g, const Eigen::Ref<const Eigen::VectorXd>& w,
                      Eigen::MatrixXd* grad, BlockTridiagonal* H) const override {
    const int T = g.states->T();
    const double c = w[0] / T;
    for (int t = 0; t < T; ++t) {
      if (grad) grad->col(t) += c * g.Jp[t].row(2).transpose();
      if (H) g.AddPositionHessian(t, Eigen::Vector3d::UnitZ(), c, H->diag[t]);
    }
  }
};

// Mean angle between world +z and the pointing direction, rad: theta = atan2(sqrt(h^2 + eps^2), z)
// with h the horizontal part of the direction. eps = 0.05 smooths the cone points of the exact
// angle (straight up and straight down, where acos has no derivative and Newton's method
// oscillates) and changes the angle by less than 0.0013 rad beyond 3 deg from them.
class OrientationFeature final : public Feature {
 public:
  static constexpr double kEps = 0.05;
  std::string name() const override { return "orientation"; }
  int Size(int) const override { return 1; }
  void Values(const WaypointStates& s, Eigen::Ref<Eigen::VectorXd> out) const override {
    double sum = 0;
    for (int t = 0; t < s.T(); ++t) {
      const double z = std::clamp(s.direction(2, t), -1.0, 1.0);
      sum += std::atan2(std::sqrt(1 - z * z + kEps * kEps), z);
    }
    out[0] = sum / s.T();
  }
  void AddDerivatives(const FeatureGeometry& g, const Eigen::Ref<const Eigen::VectorXd>& w,
                      Eigen::MatrixXd* grad, BlockTridiagonal* H) const override {
    const WaypointStates& s = *g.states;
    const double c = w[0] / s.T();
    for (int t = 0; t < s.T(); ++t) {
      const double z = std::clamp(s.direction(2, t), -1.0, 1.0);
      const double s2 = 1 - z * z + kEps * kEps;
      const double d1 = -1 / std::sqrt(s2);         // d theta / dz
      const double d2 = -z / (s2 * std::sqrt(s2));  // d^2 theta / dz^2
      const Eigen::VectorXd dz = g.Jd[t].row(2).transpose();
      if (grad) grad->col(t) += c * d1 * dz;
      if (H) {
        H->diag[t] += c * d2 * dz * dz.transpose();
        g.AddDirectionHessian(t, Eigen::Vector3d::UnitZ(), c * d1, H->diag[t]);
      }
    }
  }
};

// Joint-space step lengths ||x[i+1] - x[i]||, rad (T - 1 values).
// ||d||, smoothed at 0: sqrt(||d||^2 + eps^2) - eps (rad). A positive weight can pull a step's
// speed to zero (a pause), where the plain norm has a kink that Ipopt approaches only slowly
// (hesitant costs hit the iteration limit there); the smoothed value differs by < eps.
constexpr double kVelocitySmoothing = 1e-3;  // rad

class VelocityFeature final : public Feature {
 public:
  std::string name() const override { return "velocity"; }
  int Size(int T) const override { return T - 1; }
  void Values(const WaypointStates& s, Eigen::Ref<Eigen::VectorXd> out) const override {
    const double e = kVelocitySmoothing;
    for (int i = 0; i + 1 < s.T(); ++i)
      out[i] = std::sqrt((s.q.col(i + 1) - s.q.col(i)).squaredNorm() + e * e) - e;
  }
  void AddDerivatives(const FeatureGeometry& g, const Eigen::Ref<const Eigen::VectorXd>& w,
                      Eigen::MatrixXd* grad, BlockTridiagonal* H) const override {
    const WaypointStates& s = *g.states;
    const int D = s.D();
    const double e = kVelocitySmoothing;
    for (int i = 0; i + 1 < s.T(); ++i) {
      const Eigen::VectorXd d = s.q.col(i + 1) - s.q.col(i);
      const double r = std::sqrt(d.squaredNorm() + e * e);
      if (grad) {
        grad->col(i + 1) += w[i] * d / r;
        grad->col(i) -= w[i] * d / r;
      }
      if (H) {
        const Eigen::MatrixXd A =
            w[i] * (Eigen::MatrixXd::Identity(D, D) / r - d * d.transpose() / (r * r * r));
        H->diag[i] += A;
        H->diag[i + 1] += A;
        H->lower[i] -= A;
      }
    }
  }
};

}  // namespace

std::vector<std::string> FeatureNames() { return {"radius", "height", "orientation", "velocity"}; }

std::shared_ptr<const Feature> MakeFeature(const std::string& name) {
  if (name == "radius") return std::make_shared<RadiusFeature>();
  if (name == "height") return std::make_shared<HeightFeature>();
  if (name == "orientation") return std::make_shared<OrientationFeature>();
  if (name == "velocity") return std::make_shared<VelocityFeature>();
  throw InputError("unknown feature '" + Excerpt(name) +
                   "' (expected: radius, height, orientation, velocity)");
}

int FeatureDimension(const std::vector<std::string>& features, int T) {
  int n = 0;
  for (const auto& f : features) n += MakeFeature(f)->Size(T);
  return n;
}

FeaturizedCost::FeaturizedCost(std::shared_ptr<const RobotModel> robot,
                               std::vector<std::string> features, Eigen::VectorXd weights, int T,
                               HessianMode mode)
    : robot_(std::move(robot)),
      names_(std::move(features)),
      w_(std::move(weights)),
      T_(T),
      mode_(mode) {
  if (T_ < 3) throw InputError("featurized cost: T must be >= 3");
  if (names_.empty()) throw InputError("featurized cost: no features");
  int n = 0;
  for (const auto& name : names_) {
    for (const auto& f : features_)
      if (f->name() == name)
        throw InputError("featurized cost: feature '" + Excerpt(name) + "' twice");
    features_.push_back(MakeFeature(name));
    offset_.push_back(n);
    n += features_.back()->Size(T_);
  }
  if (w_.size() != n)
    throw InputError("featurized cost: " + std::to_string(w_.size()) + " weights for features of " +
                     std::to_string(n) + " values at T = " + std::to_string(T_));
  if (!w_.allFinite()) throw InputError("featurized cost: weights must be finite");
}

void FeaturizedCost::CheckT(const Eigen::Ref<const Eigen::MatrixXd>& x) const {
  if (x.cols() != T_)
    throw std::invalid_argument(Describe() + ": this cost was made for T = " + std::to_string(T_) +
                                " waypoints, got " + std::to_string(x.cols()));
}

Eigen::VectorXd FeaturizedCost::Features(const WaypointStates& s) const {
  if (s.T() != T_)
    throw std::invalid_argument("featurized cost: states of " + std::to_string(s.T()) +
                                " waypoints, expected " + std::to_string(T_));
  Eigen::VectorXd phi(w_.size());
  for (size_t k = 0; k < features_.size(); ++k)
    features_[k]->Values(s, phi.segment(offset_[k], features_[k]->Size(T_)));
  return phi;
}

std::vector<std::string> FeaturizedCost::WeightLabels() const {
  std::vector<std::string> out;
  for (const auto& f : features_) {
    const int n = f->Size(T_);
    for (int i = 0; i < n; ++i)
      out.push_back(n == 1 ? f->name() : f->name() + "[" + std::to_string(i) + "]");
  }
  return out;
}

std::string FeaturizedCost::Describe() const {
  std::ostringstream os;
  os << "featurized(";
  for (size_t k = 0; k < names_.size(); ++k) os << (k ? ", " : "") << names_[k];
  os << ")";
  return os.str();
}

double FeaturizedCost::DoEval(const Eigen::Ref<const Eigen::MatrixXd>& x,
                              Eigen::MatrixXd* grad) const {
  CheckT(x);
  std::vector<KinematicsData> kin;
  const WaypointStates s = KinematicStates(*robot_, x, grad ? &kin : nullptr);
  const double value = w_.dot(Features(s));
  if (grad) {
    const FeatureGeometry g = MakeFeatureGeometry(*robot_, s, std::move(kin));
    for (size_t k = 0; k < features_.size(); ++k)
      features_[k]->AddDerivatives(g, w_.segment(offset_[k], features_[k]->Size(T_)), grad,
                                   nullptr);
  }
  return value;
}

void FeaturizedCost::DoAddHessian(const Eigen::Ref<const Eigen::MatrixXd>& x, double weight,
                                  BlockTridiagonal* H) const {
  CheckT(x);
  std::vector<KinematicsData> kin;
  const WaypointStates s = KinematicStates(*robot_, x, &kin);
  const FeatureGeometry g = MakeFeatureGeometry(*robot_, s, std::move(kin));
  if (mode_ == HessianMode::kExact) {
    for (size_t k = 0; k < features_.size(); ++k) {
      const Eigen::VectorXd w = weight * w_.segment(offset_[k], features_[k]->Size(T_));
      features_[k]->AddDerivatives(g, w, nullptr, H);
    }
    return;
  }
  // Convex approximation. Velocity terms: only those with a positive weight (convex). Other
  // features: per-waypoint blocks, projected onto the PSD cone.
  const int D = robot_->dof();
  BlockTridiagonal local(D, T_);
  for (size_t k = 0; k < features_.size(); ++k) {
    Eigen::VectorXd w = weight * w_.segment(offset_[k], features_[k]->Size(T_));
    if (features_[k]->name() == "velocity") {
      w = w.cwiseMax(0);
      features_[k]->AddDerivatives(g, w, nullptr, H);
    } else {
      features_[k]->AddDerivatives(g, w, nullptr, &local);
    }
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es;
  for (int t = 0; t < T_; ++t) {
    es.compute(0.5 * (local.diag[t] + local.diag[t].transpose()));
    const Eigen::VectorXd lam = es.eigenvalues().cwiseMax(0);
    H->diag[t] += es.eigenvectors() * lam.asDiagonal() * es.eigenvectors().transpose();
  }
}

}  // namespace stylecost
