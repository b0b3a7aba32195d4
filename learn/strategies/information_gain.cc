// Information gain: the batch that tells most about which member is right (the posterior's
// samples of the featurized weights, an ensemble's networks), chosen greedily by joint
// information (query_selection.h; Sadigh et al. 2017, Biyik and Sadigh 2018).
#include "learn/query_selection.h"
#include "learn/query_strategy.h"

namespace stylecost {
namespace {

class InformationGainStrategy final : public QueryStrategy {
 public:
  std::string name() const override { return "information_gain"; }
  std::vector<int> Select(const Eigen::MatrixXd& P, int want,
                          std::vector<double>* gains) const override {
    return GreedyInformationBatch(P, want, gains);
  }
};

}  // namespace

std::shared_ptr<const QueryStrategy> MakeInformationGainStrategy() {
  return std::make_shared<InformationGainStrategy>();
}

}  // namespace stylecost
