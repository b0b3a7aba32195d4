#include "core/neural_cost.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/error.h"

namespace stylecost {

Mlp::Mlp(std::vector<int> sizes, uint64_t seed) : sizes_(std::move(sizes)) {
  if (sizes_.size() < 2) throw InputError("network: expected at least an input and an output size");
  for (int s : sizes_)
    if (s < 1 || s > 4096) throw InputError("network: layer sizes must be 1..4096");
  std::mt19937_64 rng(seed);
  for (size_t l = 0; l + 1 < sizes_.size(); ++l) {
    const int in = sizes_[l], out = sizes_[l + 1];
    const double a = std::sqrt(6.0 / (in + out));  // Glorot uniform
    std::uniform_real_distribution<double> u(-a, a);
    Eigen::MatrixXd W(out, in);
    for (int i = 0; i < W.size(); ++i) W.data()[i] = u(rng);
    W_.push_back(W);
    b_.push_back(Eigen::VectorXd::Zero(out));
  }
}

int Mlp::num_params() const {
  int n = 0;
  for (size_t l = 0; l < W_.size(); ++l) n += W_[l].size() + b_[l].size();
  return n;
}

Eigen::VectorXd Mlp::params() const {
  Eigen::VectorXd p(num_params());
  int k = 0;
  for (size_t l = 0; l < W_.size(); ++l) {
    p.segment(k, W_[l].size()) = Eigen::Map<const Eigen::VectorXd>(W_[l].data(), W_[l].size());
    k += W_[l].size();
    p.segment(k, b_[l].size()) = b_[l];
    k += b_[l].size();
  }
  return p;
}

void Mlp::set_params(const Eigen::VectorXd& p) {
  if (p.size() != num_params()) throw std::invalid_argument("Mlp::set_params: wrong size");
  int k = 0;
  for (size_t l = 0; l < W_.size(); ++l) {
    Eigen::Map<Eigen::VectorXd>(W_[l].data(), W_[l].size()) = p.segment(k, W_[l].size());
    k += W_[l].size();
    b_[l] = p.segment(k, b_[l].size());
    k += b_[l].size();
  }
}

namespace {

// tanh through Eigen's vectorized exp: tanh(h) = 1 - 2 / (exp(2 h) + 1); exact at +-infinity
// (std::tanh per element was a third of a training step).
Eigen::MatrixXd Tanh(const Eigen::MatrixXd& h) {
  return (1.0 - 2.0 / ((2.0 * h.array()).exp() + 1.0)).matrix();
}

// splitmix64: a fast stream for the dropout masks, seeded from the caller's generator.
struct SplitMix {
  uint64_t s;
  uint64_t Next() {
    uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double Uniform() { return (Next() >> 11) * 0x1.0p-53; }
};

}  // namespace

Eigen::MatrixXd Mlp::Forward(const Eigen::Ref<const Eigen::MatrixXd>& Z, Cache* cache,
                             double dropout, std::mt19937_64* rng) const {
  if (Z.rows() != inputs()) throw std::invalid_argument("Mlp::Forward: wrong input size");
  const int L = num_layers();
  Eigen::MatrixXd a = Z;
  if (cache) {
    cache->acts.assign(1, Z);
    cache->masks.clear();
  }
  SplitMix mix{rng ? (*rng)() : 0};
  const double keep = 1 - dropout, gain = 1 / keep;
  for (int l = 0; l < L; ++l) {
    Eigen::MatrixXd h = W_[l] * a;
    h.colwise() += b_[l];
    if (l == L - 1) return h;
    a = Tanh(h);
    if (dropout > 0 && rng) {
      Eigen::MatrixXd m(a.rows(), a.cols());
      for (int i = 0; i < m.size(); ++i) m.data()[i] = mix.Uniform() < keep ? gain : 0.0;
      if (cache) cache->masks.push_back(m);
      if (cache) cache->acts.push_back(a);  // tanh before dropout (for the derivative)
      a = a.cwiseProduct(m);
    } else if (cache) {
      cache->acts.push_back(a);
    }
  }
  return a;
}

Eigen::MatrixXd Mlp::Backward(const Cache& cache, const Eigen::Ref<const Eigen::MatrixXd>& dY,
                              Eigen::VectorXd* grad) const {
  const int L = num_layers();
  const bool drop = !cache.masks.empty();
  // Offsets of each layer's parameters.
  std::vector<int> off(L);
  int k = 0;
  for (int l = 0; l < L; ++l) {
    off[l] = k;
    k += W_[l].size() + b_[l].size();
  }
  Eigen::MatrixXd delta = dY;
  for (int l = L - 1; l >= 0; --l) {
    // Input of layer l: Z for l = 0, else the hidden activation after dropout.
    const Eigen::MatrixXd in =
        l == 0 ? cache.acts[0]
               : (drop ? Eigen::MatrixXd(cache.acts[l].cwiseProduct(cache.masks[l - 1]))
                       : cache.acts[l]);
    if (grad) {
      Eigen::Map<Eigen::MatrixXd>(grad->data() + off[l], W_[l].rows(), W_[l].cols()) +=
          delta * in.transpose();
      grad->segment(off[l] + W_[l].size(), b_[l].size()) += delta.rowwise().sum();
    }
    Eigen::MatrixXd up = W_[l].transpose() * delta;
    if (l == 0) return up;
    const Eigen::MatrixXd& th = cache.acts[l];  // tanh values
    up.array() *= 1 - th.array().square();
    if (drop) up.array() *= cache.masks[l - 1].array();
    delta = std::move(up);
  }
  return delta;
}

Eigen::MatrixXd Mlp::InputJacobian(const Eigen::Ref<const Eigen::VectorXd>& z) const {
  const int L = num_layers();
  Eigen::VectorXd a = z;
  Eigen::MatrixXd J = Eigen::MatrixXd::Identity(inputs(), inputs());
  for (int l = 0; l < L; ++l) {
    Eigen::VectorXd h = W_[l] * a + b_[l];
    J = W_[l] * J;
    if (l == L - 1) break;
    a = Tanh(h);
    J = (1 - a.array().square()).matrix().asDiagonal() * J;
  }
  return J;
}

int NeuralInputSize(int D, int context, bool motion) {
  return context * D + 7 + (motion ? kMotionContextSize : 0);
}

Eigen::MatrixXd NeuralInputs(const WaypointStates& s, int context, bool motion) {
  const int D = s.D(), T = s.T();
  Eigen::MatrixXd in(NeuralInputSize(D, context, motion), T);
  const int c = context * D;
  for (int t = 0; t < T; ++t) {
    for (int k = 0; k < context; ++k) in.col(t).segment(k * D, D) = s.q.col(std::max(t - k, 0));
    in(c, t) = T > 1 ? t / static_cast<double>(T - 1) : 0.0;
    in.col(t).segment(c + 1, 3) = s.position.col(t);
    in.col(t).segment(c + 4, 3) = s.direction.col(t);
  }
  if (motion) in.bottomRows(kMotionContextSize) = MotionContextValues(s);
  return in;
}

NeuralCost::NeuralCost(std::shared_ptr<const RobotModel> robot, Mlp mlp, Eigen::VectorXd input_mean,
                       Eigen::VectorXd input_scale, double output_scale, bool motion)
    : robot_(std::move(robot)),
      mlp_(std::move(mlp)),
      mean_(std::move(input_mean)),
      scale_(std::move(input_scale)),
      out_scale_(output_scale),
      motion_(motion) {
  if (!(out_scale_ > 0) || !std::isfinite(out_scale_))
    throw InputError("neural cost: the output scale must be positive and finite");
  const int D = robot_->dof();
  if (mlp_.num_layers() >= 1 && mlp_.inputs() == NeuralInputSize(D, 3, motion_)) context_ = 3;
  const int n = NeuralInputSize(D, context_, motion_);
  if (mlp_.num_layers() < 1 || mlp_.inputs() != n) {
    const std::string extra = motion_ ? " + " + std::to_string(kMotionContextSize) : "";
    throw InputError("neural cost: the network takes " + std::to_string(mlp_.inputs()) +
                     " inputs; this arm needs 2 D + 7" + extra + " = " +
                     std::to_string(NeuralInputSize(D, 2, motion_)) + " (or 3 D + 7" + extra +
                     " = " + std::to_string(NeuralInputSize(D, 3, motion_)) + " with context 3)" +
                     (motion_ ? " with motion inputs" : ""));
  }
  if (mean_.size() != n || scale_.size() != n)
    throw InputError("neural cost: input normalization must have " + std::to_string(n) +
                     " entries");
  if (!(scale_.array() > 0).all() || !mean_.allFinite() || !scale_.allFinite())
    throw InputError("neural cost: input scales must be positive and finite");
}

std::string NeuralCost::Describe() const {
  std::ostringstream os;
  os << "neural(";
  for (size_t i = 0; i < mlp_.sizes().size(); ++i) os << (i ? "-" : "") << mlp_.sizes()[i];
  os << ")";
  if (context_ != 2) os << " context " << context_;
  if (motion_) os << " motion inputs";
  return os.str();
}

Eigen::MatrixXd NeuralCost::Normalized(const WaypointStates& s) const {
  Eigen::MatrixXd z = NeuralInputs(s, context_, motion_);
  z.colwise() -= mean_;
  z.array().colwise() /= scale_.array();
  return z;
}

double NeuralCost::Value(const WaypointStates& s) const {
  return out_scale_ * mlp_.Forward(Normalized(s), nullptr).squaredNorm();
}

double NeuralCost::DoEval(const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::MatrixXd* grad) const {
  std::vector<KinematicsData> kin;
  const WaypointStates s = KinematicStates(*robot_, x, grad ? &kin : nullptr);
  const Eigen::MatrixXd z = Normalized(s);
  Mlp::Cache cache;
  const Eigen::MatrixXd y = mlp_.Forward(z, grad ? &cache : nullptr);
  if (!grad) return out_scale_ * y.squaredNorm();
  Eigen::MatrixXd din = mlp_.Backward(cache, 2 * out_scale_ * y, nullptr);
  din.array().colwise() /= scale_.array();
  const FeatureGeometry g = MakeFeatureGeometry(*robot_, s, std::move(kin));
  const int D = s.D(), T = s.T(), c = context_ * D;
  Eigen::Matrix3Xd dpos = din.middleRows(c + 1, 3);
  if (motion_) {  // through the motion context (dense: its normalizers see every step)
    Eigen::MatrixXd dq = Eigen::MatrixXd::Zero(D, T);
    MotionContextBackward(ComputeMotionContext(s), din.bottomRows(kMotionContextSize), &dpos, &dq);
    *grad += dq;
  }
  for (int t = 0; t < T; ++t) {
    grad->col(t) +=
        g.Jp[t].transpose() * dpos.col(t) + g.Jd[t].transpose() * din.col(t).segment(c + 4, 3);
    for (int k = 0; k < context_; ++k)
      grad->col(std::max(t - k, 0)) += din.col(t).segment(k * D, D);
  }
  return out_scale_ * y.squaredNorm();
}

void NeuralCost::InputDerivatives(const FeatureGeometry& g, const MotionContext& mc, int t,
                                  std::vector<Eigen::MatrixXd>* Dk,
                                  std::vector<int>* waypoints) const {
  const int D = robot_->dof();
  const int n = NeuralInputSize(D, context_, motion_), c = context_ * D;
  Dk->assign(context_, Eigen::MatrixXd::Zero(n, D));
  waypoints->resize(context_);
  for (int k = 0; k < context_; ++k) {
    const int w = std::max(t - k, 0);
    const int first = std::min(k, t);  // the first lag that clamps to waypoint w
    (*waypoints)[k] = w;
    (*Dk)[first].middleRows(k * D, D) += Eigen::MatrixXd::Identity(D, D);
  }
  (*Dk)[0].middleRows(c + 1, 3) = g.Jp[t];
  (*Dk)[0].middleRows(c + 4, 3) = g.Jd[t];
  if (motion_ && t >= 1) {  // normalizers held fixed (header)
    const LocalMotionJacobian J = LocalMotionJacobians(mc, t);
    for (int k = 0; k < 2; ++k)
      (*Dk)[k].bottomRows(kMotionContextSize) += J.dp[k] * g.Jp[t - k] + J.dq[k];
  }
}

void NeuralCost::DoAddDenseHessian(const Eigen::Ref<const Eigen::MatrixXd>& x, double weight,
                                   Eigen::MatrixXd* H) const {
  AddDifferencedHessian(*this, x, weight, H);
}

void NeuralCost::DoAddHessian(const Eigen::Ref<const Eigen::MatrixXd>& x, double weight,
                              BlockTridiagonal* H) const {
  std::vector<KinematicsData> kin;
  const WaypointStates s = KinematicStates(*robot_, x, &kin);
  const Eigen::MatrixXd z = Normalized(s);
  const FeatureGeometry g = MakeFeatureGeometry(*robot_, s, std::move(kin));
  const MotionContext mc = motion_ ? ComputeMotionContext(s) : MotionContext{};
  std::vector<Eigen::MatrixXd> Dk, J(context_);
  std::vector<int> w;
  const Eigen::VectorXd inv_scale = scale_.cwiseInverse();
  const double c = 2 * weight * out_scale_;
  for (int t = 0; t < s.T(); ++t) {
    const Eigen::MatrixXd Jin = mlp_.InputJacobian(z.col(t)) * inv_scale.asDiagonal();
    InputDerivatives(g, mc, t, &Dk, &w);
    const int lags = std::min(context_, t + 1);  // distinct waypoints t, t-1, ... >= 0
    for (int k = 0; k < lags; ++k) J[k] = Jin * Dk[k];
    for (int k = 0; k < lags; ++k) {
      H->diag[t - k] += c * J[k].transpose() * J[k];
      if (k + 1 < lags) H->lower[t - k - 1] += c * J[k].transpose() * J[k + 1];
    }
    if (lags == 3) {  // the (t, t-2) cross term, bounded on the diagonal (header)
      H->diag[t] += c * J[0].transpose() * J[0];
      H->diag[t - 2] += c * J[2].transpose() * J[2];
    }
  }
}

}  // namespace stylecost
