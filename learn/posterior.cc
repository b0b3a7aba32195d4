#include "learn/posterior.h"

#include <Eigen/Cholesky>
#include <chrono>
#include <cmath>
#include <random>
#include <stdexcept>

namespace stylecost {
namespace {

double Softplus(double u) { return u > 0 ? u + std::log1p(std::exp(-u)) : std::log1p(std::exp(u)); }

Eigen::MatrixXd UnitColumns(const Eigen::MatrixXd& s) {
  Eigen::MatrixXd u = s;
  for (int i = 0; i < u.cols(); ++i) {
    const double n = u.col(i).norm();
    if (n > 0) u.col(i) /= n;
  }
  return u;
}

}  // namespace

double Cosine(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const double n = a.norm() * b.norm();
  return n > 0 ? a.dot(b) / n : 0;
}

Eigen::VectorXd LinearPosterior::MeanDirection() const {
  const Eigen::VectorXd m = UnitColumns(samples).rowwise().mean();
  const double n = m.norm();
  return n > 0 ? Eigen::VectorXd(m / n) : m;
}

Eigen::VectorXd LinearPosterior::DirectionSpread() const {
  const Eigen::MatrixXd u = UnitColumns(samples);
  const Eigen::VectorXd m = u.rowwise().mean();
  return ((u.colwise() - m).array().square().rowwise().sum() /
          std::max<Eigen::Index>(1, u.cols() - 1))
      .sqrt();
}

double LinearPosterior::MeanCosine(const Eigen::VectorXd& truth) const {
  double c = 0;
  for (int i = 0; i < samples.cols(); ++i) c += Cosine(samples.col(i), truth);
  return samples.cols() ? c / samples.cols() : 0;
}

double PriorSigma(const PosteriorOptions& o, int k) {
  return o.prior_norm / std::sqrt(static_cast<double>(std::max(1, k)));
}

double LogPosterior(const Eigen::VectorXd& w, const Eigen::MatrixXd& D, const Eigen::VectorXd& y,
                    double sigma, double lapse) {
  const Eigen::VectorXd u = D.transpose() * w;
  double lp = -0.5 * w.squaredNorm() / (sigma * sigma);
  for (int i = 0; i < u.size(); ++i) {
    if (lapse <= 0) {  // log sigma(u) y + log sigma(-u) (1 - y) = y u - softplus(u)
      lp += y[i] * u[i] - Softplus(u[i]);
      continue;
    }
    // log P(A) = log(lapse / 2 + (1 - lapse) sigma(u)), stable for large |u|.
    const double la = std::log(lapse / 2 + (1 - lapse) * std::exp(-Softplus(-u[i])));
    const double lb = std::log(lapse / 2 + (1 - lapse) * std::exp(-Softplus(u[i])));
    lp += y[i] * la + (1 - y[i]) * lb;
  }
  return lp;
}

LinearPosterior SampleLinearPosterior(const std::vector<Eigen::VectorXd>& dphi,
                                      const std::vector<Choice>& choices, int k,
                                      const PosteriorOptions& o, uint64_t seed) {
  const auto t0 = std::chrono::steady_clock::now();
  if (dphi.size() != choices.size())
    throw std::invalid_argument("SampleLinearPosterior: one feature difference per choice");
  if (!(o.prior_norm > 0) || o.samples < 1 || o.burn_in < 0 || o.thin < 1 ||
      !(o.lapse >= 0 && o.lapse < 1))
    throw std::invalid_argument("SampleLinearPosterior: bad options");
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> u01(0, 1);
  LinearPosterior out;
  out.samples.resize(k, o.samples);
  const double sigma = PriorSigma(o, k);
  const int n = static_cast<int>(dphi.size());
  if (n == 0) {  // the prior itself
    for (int s = 0; s < o.samples; ++s)
      for (int j = 0; j < k; ++j) out.samples(j, s) = sigma * g(rng);
    out.map = Eigen::VectorXd::Zero(k);
    out.acceptance = 1;
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
  }
  Eigen::MatrixXd D(k, n);
  Eigen::VectorXd y(n);
  std::vector<Eigen::VectorXd> pa, pb;
  for (int i = 0; i < n; ++i) {
    if (dphi[i].size() != k) throw std::invalid_argument("SampleLinearPosterior: feature size");
    D.col(i) = dphi[i];
    y[i] = LabelOf(choices[i]);
    pa.push_back(Eigen::VectorXd::Zero(k));
    pb.push_back(dphi[i]);
  }
  // MAP: FitLinear minimizes mean CE + l2/2 ||w||^2, i.e. the log posterior / n when
  // n l2 = 1 / sigma^2.
  out.map = FitLinear(pa, pb, choices, 1 / (n * sigma * sigma), nullptr);
  // Laplace: H = sum_i p_i (1 - p_i) d_i d_i^T + I / sigma^2; proposals ~ N(0, c^2 H^-1).
  Eigen::MatrixXd H = Eigen::MatrixXd::Identity(k, k) / (sigma * sigma);
  const Eigen::VectorXd um = D.transpose() * out.map;
  for (int i = 0; i < n; ++i) {
    const double p = 1 / (1 + std::exp(-um[i]));
    H += p * (1 - p) * D.col(i) * D.col(i).transpose();
  }
  // H = L L^T; a step L^-T z has covariance H^-1.
  const Eigen::LLT<Eigen::MatrixXd> llt(H);
  const Eigen::MatrixXd Lt = llt.matrixU();  // L^T
  double c = 2.38 / std::sqrt(static_cast<double>(k));
  Eigen::VectorXd w = out.map, z(k);
  double lp = LogPosterior(w, D, y, sigma, o.lapse);
  int accepted = 0, tried = 0, window_acc = 0, window = 0;
  const int total = o.burn_in + o.samples * o.thin;
  for (int step = 0, kept = 0; step < total; ++step) {
    for (int j = 0; j < k; ++j) z[j] = g(rng);
    const Eigen::VectorXd prop = w + c * Lt.triangularView<Eigen::Upper>().solve(z);
    const double lq = LogPosterior(prop, D, y, sigma, o.lapse);
    const bool accept = std::log(u01(rng)) < lq - lp;
    if (accept) {
      w = prop;
      lp = lq;
    }
    if (step < o.burn_in) {  // adapt the step size towards ~30% acceptance
      window_acc += accept;
      if (++window == 25) {
        const double rate = window_acc / 25.0;
        c *= std::exp(rate - 0.3);
        window = window_acc = 0;
      }
      continue;
    }
    ++tried;
    accepted += accept;
    if ((step - o.burn_in + 1) % o.thin == 0) out.samples.col(kept++) = w;
  }
  out.acceptance = tried ? accepted / static_cast<double>(tried) : 0;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace stylecost
