// Query strategies: how the learning loop chooses the pairs it asks (learn/trainer.h), behind one
// interface and a registry. `random` asks the paper's pairs (x0 and its variations on one
// instance); active strategies get a pool of executed motions over several instances and choose
// among its within-instance pairs by what the learner's members predict (query_selection.h).
//
// A new strategy is one file (a class deriving from QueryStrategy) plus one line in
// BuiltinStrategies() (learn/query_strategy.cc), or RegisterQueryStrategy() at run time.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

namespace stylecost {

class QueryStrategy {
 public:
  virtual ~QueryStrategy() = default;
  virtual std::string name() const = 0;
  // false: the paper's batch (x0 of the batch's instance and its variations, paired as
  // QueryPairs pairs them); Select is never called.
  virtual bool needs_pool() const { return true; }
  // true: the pool is scored by the kind's committee (LearnedCostKind::Committee: bootstrap fits
  // for the featurized cost), else by the current cost's own members (posterior samples, the
  // ensemble's networks).
  virtual bool committee() const { return false; }
  // Chooses up to `want` rows of P (candidate pairs x members: P(A preferred | member)); gains[j]
  // is what pick j added in nats (left empty when the strategy does not measure it).
  virtual std::vector<int> Select(const Eigen::MatrixXd& P, int want,
                                  std::vector<double>* gains) const = 0;
};

// The registry.
const QueryStrategy* FindQueryStrategy(const std::string& name);  // nullptr when unknown
std::vector<std::string> QueryStrategyNames();                    // in registration order
std::string QueryStrategyList();                                  // "random, information_gain, ..."
// Adds a strategy (a plugin, a test's toy). Throws std::invalid_argument for a taken name.
void RegisterQueryStrategy(std::shared_ptr<const QueryStrategy> s);

// The built-in strategies, one file each (learn/strategies/).
std::shared_ptr<const QueryStrategy> MakeRandomStrategy();
std::shared_ptr<const QueryStrategy> MakeInformationGainStrategy();
std::shared_ptr<const QueryStrategy> MakeDisagreementStrategy();

}  // namespace stylecost
