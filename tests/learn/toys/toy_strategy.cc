// A toy query strategy, to show that a strategy is one file plus one registry line: uncertainty
// sampling, the pairs whose mean predicted P(A preferred) is nearest 1/2.
#include <algorithm>
#include <cmath>
#include <numeric>

#include "tests/learn/toys/toys.h"

namespace stylecost::test {
namespace {

class UncertaintyStrategy final : public QueryStrategy {
 public:
  std::string name() const override { return "uncertainty"; }
  std::vector<int> Select(const Eigen::MatrixXd& P, int want, std::vector<double>*) const override {
    std::vector<int> rows(P.rows());
    std::iota(rows.begin(), rows.end(), 0);
    std::stable_sort(rows.begin(), rows.end(), [&](int a, int b) {
      return std::abs(P.row(a).mean() - 0.5) < std::abs(P.row(b).mean() - 0.5);
    });
    rows.resize(std::min<size_t>(rows.size(), want));
    return rows;
  }
};

}  // namespace

std::shared_ptr<const QueryStrategy> MakeUncertaintyStrategy() {
  return std::make_shared<UncertaintyStrategy>();
}

}  // namespace stylecost::test
