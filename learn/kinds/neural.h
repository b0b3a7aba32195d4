// The neural cost kind (paper, Section II-C): an MLP on each waypoint, its predecessor, the step
// index and forward kinematics, C = sum_t ||y_t||^2 (core/neural_cost.h), trained by Adam with
// dropout and rotations about z (learn/preferences.h). With ensemble > 1 it trains that many
// networks (other seeds, bootstrap resamples) and plans with the first; the others are the
// members active queries score pools by.
#pragma once

#include <memory>

#include "core/neural_cost.h"
#include "learn/cost_kind.h"
#include "learn/preferences.h"

namespace stylecost {

struct TrainConfig;
// The networks' options (experiment files: neural:; learn/preferences.h).
NeuralTrainOptions& NeuralOptions(TrainConfig& c);
const NeuralTrainOptions& NeuralOptions(const TrainConfig& c);

class NeuralModel final : public LearnedModel {
 public:
  // members: the ensemble (its first is the cost; empty: the cost alone).
  explicit NeuralModel(std::shared_ptr<const NeuralCost> cost,
                       std::vector<std::shared_ptr<const NeuralCost>> members = {});
  std::shared_ptr<const Cost> cost() const override { return cost_; }
  double Score(const WaypointStates& s) const override { return cost_->Value(s); }
  // Each member's cost before its output scaling.
  Eigen::MatrixXd MemberCosts(const std::vector<WaypointStates>& motions) const override;
  const NeuralCost& neural() const { return *cost_; }

 private:
  std::shared_ptr<const NeuralCost> cost_;
  std::vector<std::shared_ptr<const NeuralCost>> members_;
};

std::shared_ptr<const LearnedCostKind> MakeNeuralKind();

}  // namespace stylecost
