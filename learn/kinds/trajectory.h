// The trajectory-level cost kind (issue 25): a Bayesian linear preference model on whole-motion
// descriptors (core/motion_descriptors.h: the hand's peak-normalized speed distribution, surges,
// jerk, lift, pointing, peak speed, path length), C = w^T z, the descriptors standardized over
// the labelled motions and softly clipped at 3 sd (core/motion_descriptors.h). Its posterior over w
// (learn/posterior.h) gives information-gain queries; it plans with the posterior's mean direction
// (unit norm, so that lambda keeps its meaning, as the featurized cost).
#pragma once

#include <memory>

#include "core/motion_descriptors.h"
#include "learn/cost_kind.h"
#include "learn/posterior.h"

namespace stylecost {

struct TrainConfig;

// Its options (experiment files: trajectory:).
struct TrajectoryConfig {
  PosteriorOptions posterior = [] {
    PosteriorOptions p;
    p.prior_norm = 5;  // per unit of the standardized descriptors
    return p;
  }();
  std::string estimate = "mean";  // "mean" (direction) or "map"
  template <class V>
  void Visit(V& v) {
    posterior.Visit(v);
    v.OneOf("estimate", estimate, {"mean", "map"});
  }
};
TrajectoryConfig& TrajectoryOptions(TrainConfig& c);
const TrajectoryConfig& TrajectoryOptions(const TrainConfig& c);

class TrajectoryModel final : public LearnedModel {
 public:
  // samples: k x S weight samples of the standardized descriptors (not in the file).
  explicit TrajectoryModel(std::shared_ptr<const MotionDescriptorCost> cost,
                           Eigen::MatrixXd samples = {}, Eigen::VectorXd spread = {});
  std::shared_ptr<const Cost> cost() const override { return cost_; }
  double Score(const WaypointStates& s) const override { return cost_->Value(s); }
  Eigen::MatrixXd MemberCosts(const std::vector<WaypointStates>& motions) const override;
  std::optional<NamedWeights> Weights() const override;
  Eigen::VectorXd WeightSpread() const override { return spread_; }
  const MotionDescriptorCost& descriptors() const { return *cost_; }

 private:
  std::shared_ptr<const MotionDescriptorCost> cost_;
  Eigen::MatrixXd samples_;
  Eigen::VectorXd spread_;
};

std::shared_ptr<const LearnedCostKind> MakeTrajectoryKind();

}  // namespace stylecost
