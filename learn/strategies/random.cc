// The paper's queries (Section II-D.2): x0 under the current cost and its smooth variations on
// the batch's instance, paired (x0, x'1), (x'1, x'2), (x0, x'3), ...
#include "learn/query_strategy.h"

namespace stylecost {
namespace {

class RandomStrategy final : public QueryStrategy {
 public:
  std::string name() const override { return "random"; }
  bool needs_pool() const override { return false; }
  std::vector<int> Select(const Eigen::MatrixXd&, int, std::vector<double>*) const override {
    return {};  // never called: the loop asks the paper's pairs
  }
};

}  // namespace

std::shared_ptr<const QueryStrategy> MakeRandomStrategy() {
  return std::make_shared<RandomStrategy>();
}

}  // namespace stylecost
