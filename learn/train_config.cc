#include "learn/train_config.h"

#include "core/error.h"
#include "learn/styles.h"

namespace stylecost {

KindOptionSet::KindOptionSet() {
  for (const LearnedCostKind* k : CostKinds())
    if (auto o = k->MakeOptions()) all_.emplace_back(k->name(), std::move(o));
}

KindOptionSet::KindOptionSet(const KindOptionSet& o) { *this = o; }

KindOptionSet& KindOptionSet::operator=(const KindOptionSet& o) {
  if (this == &o) return *this;
  all_.clear();
  for (const auto& [name, opts] : o.all_) all_.emplace_back(name, opts->Clone());
  return *this;
}

KindOptions* KindOptionSet::Find(const std::string& kind) const {
  for (const auto& [name, opts] : all_)
    if (name == kind) return opts.get();
  throw std::logic_error("cost kind '" + kind + "' has no options");
}

const LearnedCostKind& TrainConfig::Kind() const {
  const LearnedCostKind* k = FindCostKind(kind);
  if (!k) throw InputError("kind: expected one of " + CostKindList() + ", got '" + kind + "'");
  return *k;
}

const QueryStrategy& TrainConfig::Strategy() const {
  const std::string name = StrategyName();
  const QueryStrategy* s = FindQueryStrategy(name);
  if (!s)
    throw InputError("strategy: expected one of " + QueryStrategyList() + ", got '" + name + "'");
  return *s;
}

std::string TrainConfig::StrategyName() const {
  return strategy.empty() ? Kind().default_strategy() : strategy;
}

std::vector<std::string> TrainConfig::Features() const {
  return features.empty() ? DefaultFeatures(style) : features;
}

std::string TrainConfig::Validate() const {
  if (!FindCostKind(kind))
    return "kind: expected one of " + CostKindList() + ", got '" + kind + "'";
  if (!FindQueryStrategy(StrategyName()))
    return "strategy: expected one of " + QueryStrategyList() + ", got '" + StrategyName() + "'";
  if (!LabelsRule().Accepts(labels))
    return "labels: expected " + LabelsRule().Describe(true) + ", got " + std::to_string(labels);
  if (batch < 1) return "batch: expected at least one query per batch";
  if (T < 3) return "T: expected at least 3 waypoints";
  const QueryStrategy& s = Strategy();
  if (s.needs_pool()) {
    if (batch > 10)
      return "batch: " + s.name() + " chooses at most 10 queries per batch, got " +
             std::to_string(batch);
    if (queries.candidates < 2 * queries.instances)
      return "queries.candidates: expected at least 2 motions per pool instance (" +
             std::to_string(queries.instances) + " instances), got " +
             std::to_string(queries.candidates);
  }
  return Kind().Validate(*this, s.needs_pool());
}

}  // namespace stylecost
