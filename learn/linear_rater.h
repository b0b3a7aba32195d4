// A ground-truth rater whose cost is linear in the style features of the tracked motion (for
// benchmarks where the true weights are known): C(m) = w . phi(m), phi on the MuJoCo-tracked
// states at the waypoint times (exactly what the featurized learner reads), and
//   P(A) = (1 - lapse) sigma(beta (C(B) - C(A))) + lapse / 2.
#pragma once

#include <memory>
#include <random>

#include "learn/raters.h"
#include "learn/style_cost.h"

namespace stylecost {

class LinearRater final : public Rater {
 public:
  // Each answer draws from its own stream, seeded by (seed, query id), like SimulatedRater.
  LinearRater(std::shared_ptr<const FeaturizedCost> truth, Eigen::Vector3d base, double beta,
              double lapse, uint64_t seed);
  Choice Answer(const RaterQuery& q) override;
  std::string Describe() const override;
  double CostOf(const TrackedMotion& m) const;  // w . phi
  int answered() const { return answered_; }
  // Answers equal to what a noise-free rater (beta infinite, no lapse) would give.
  int agreed() const { return agreed_; }

 private:
  std::shared_ptr<const FeaturizedCost> truth_;
  Eigen::Vector3d base_;
  double beta_, lapse_;
  uint64_t seed_;
  int answered_ = 0, agreed_ = 0;
};

// A unit vector drawn uniformly on the sphere in R^k.
Eigen::VectorXd UniformUnitVector(int k, std::mt19937_64* rng);

}  // namespace stylecost
