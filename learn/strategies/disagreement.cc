// Disagreement (query by committee, BALD): the pairs a committee disagrees on most, chosen
// greedily by joint information. The committee is the kind's (LearnedCostKind::Committee): MAP
// fits on bootstrap resamples of the labels for the featurized cost, the ensemble for the neural.
#include "learn/query_selection.h"
#include "learn/query_strategy.h"

namespace stylecost {
namespace {

class DisagreementStrategy final : public QueryStrategy {
 public:
  std::string name() const override { return "disagreement"; }
  bool committee() const override { return true; }
  std::vector<int> Select(const Eigen::MatrixXd& P, int want,
                          std::vector<double>* gains) const override {
    return GreedyInformationBatch(P, want, gains);
  }
};

}  // namespace

std::shared_ptr<const QueryStrategy> MakeDisagreementStrategy() {
  return std::make_shared<DisagreementStrategy>();
}

}  // namespace stylecost
