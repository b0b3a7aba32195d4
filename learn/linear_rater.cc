#include "learn/linear_rater.h"

#include <cmath>

#include "core/error.h"

namespace stylecost {

LinearRater::LinearRater(std::shared_ptr<const FeaturizedCost> truth, Eigen::Vector3d base,
                         double beta, double lapse, uint64_t seed)
    : truth_(std::move(truth)), base_(base), beta_(beta), lapse_(lapse), seed_(seed) {
  if (!truth_) throw std::invalid_argument("LinearRater: no true cost");
  if (!(beta_ >= 0) || !(lapse_ >= 0 && lapse_ <= 1))
    throw InputError("linear rater: beta >= 0, lapse in [0, 1]");
}

double LinearRater::CostOf(const TrackedMotion& m) const {
  return truth_->weights().dot(truth_->Features(TrackedStates(m, base_)));
}

Choice LinearRater::Answer(const RaterQuery& q) {
  const double ca = CostOf(*q.a), cb = CostOf(*q.b);
  std::mt19937_64 rng(seed_ ^ (0x9e3779b97f4a7c15ULL * (static_cast<uint64_t>(q.id) + 1)));
  const double r = std::uniform_real_distribution<double>(0, 1)(rng);
  const double u = beta_ * (cb - ca);
  const double pa = (1 - lapse_) / (1 + std::exp(-u)) + lapse_ / 2;
  const Choice c = r < pa ? Choice::kA : Choice::kB;
  ++answered_;
  agreed_ += (c == Choice::kA) == (ca < cb);
  return c;
}

std::string LinearRater::Describe() const {
  return "linear rater on " + truth_->Describe() + " (beta " + std::to_string(beta_) + ", lapse " +
         std::to_string(lapse_) + ")";
}

Eigen::VectorXd UniformUnitVector(int k, std::mt19937_64* rng) {
  std::normal_distribution<double> g(0, 1);
  Eigen::VectorXd v(k);
  do {
    for (int i = 0; i < k; ++i) v[i] = g(*rng);
  } while (v.norm() < 1e-9);
  return v.normalized();
}

}  // namespace stylecost
