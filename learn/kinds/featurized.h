// The featurized cost kind (paper, Section II-B): C = w^T phi(x) on end-effector radius, height,
// orientation and per-step velocity, learned as a posterior over w (learn/posterior.h). It plans
// with the posterior's mean direction (or the MAP's), a unit vector so that lambda keeps its
// meaning; its members are the posterior's samples.
#pragma once

#include <memory>

#include "learn/cost_kind.h"
#include "learn/posterior.h"

namespace stylecost {

struct TrainConfig;

// The featurized learner's options (experiment files: featurized:): the posterior over the
// weights (learn/posterior.h) and which estimate plans.
struct FeaturizedConfig {
  PosteriorOptions posterior;
  std::string estimate = "mean";  // the cost that plans: "mean" (direction) or "map"
  template <class V>
  void Visit(V& v) {
    posterior.Visit(v);
    v.OneOf("estimate", estimate, {"mean", "map"});
  }
};
FeaturizedConfig& FeaturizedOptions(TrainConfig& c);
const FeaturizedConfig& FeaturizedOptions(const TrainConfig& c);

class FeaturizedModel final : public LearnedModel {
 public:
  // samples: k x S weight samples (unnormalized; not in the file); spread: sd of each unit-norm
  // weight over them (from the file's training.posterior.direction_sd once loaded).
  explicit FeaturizedModel(std::shared_ptr<const FeaturizedCost> cost, Eigen::MatrixXd samples = {},
                           Eigen::VectorXd spread = {});
  std::shared_ptr<const Cost> cost() const override { return cost_; }
  double Score(const WaypointStates& s) const override;
  Eigen::MatrixXd MemberCosts(const std::vector<WaypointStates>& motions) const override;
  int T() const override { return cost_->T(); }
  std::optional<NamedWeights> Weights() const override;
  Eigen::VectorXd WeightSpread() const override { return spread_; }

  const FeaturizedCost& featurized() const { return *cost_; }
  const Eigen::MatrixXd& samples() const { return samples_; }

 private:
  std::shared_ptr<const FeaturizedCost> cost_;
  Eigen::MatrixXd samples_;
  Eigen::VectorXd spread_;
};

std::shared_ptr<const LearnedCostKind> MakeFeaturizedKind();
// The featurized model of a cost (nullptr when it is of another kind): for what only weights
// have (the label-efficiency benchmark's alignment to known true weights).
const FeaturizedModel* AsFeaturized(const StyleCost& c);
// A style cost from given weights (Python's FeaturizedCost).
StyleCost MakeFeaturizedStyleCost(const std::string& style,
                                  std::shared_ptr<const FeaturizedCost> cost);

}  // namespace stylecost
