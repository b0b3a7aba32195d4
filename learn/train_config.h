// What the learning loop trains and how: one configuration with its fields listed once, in Visit
// (core/config_rule.h). Experiment files read VisitShared at their top level (styles overlay
// labels and features), `stylecost train` makes its flags from Visit (learn's CliIn in
// tools/cli/), Python's train() reads its keyword arguments through it, so the names and bounds
// are the same everywhere.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/config_rule.h"
#include "core/config_visitor.h"
#include "core/trajectory.h"
#include "learn/cost_kind.h"
#include "learn/queries.h"
#include "learn/query_strategy.h"

namespace stylecost {

// Every registered kind's options (LearnedCostKind::MakeOptions), copied deeply with the
// configuration; visited as one section per kind, named after it.
class KindOptionSet {
 public:
  KindOptionSet();  // the registry's kinds, with their defaults
  KindOptionSet(const KindOptionSet& o);
  KindOptionSet& operator=(const KindOptionSet& o);
  KindOptionSet(KindOptionSet&&) = default;
  KindOptionSet& operator=(KindOptionSet&&) = default;
  // The options of `kind` as the type its MakeOptions made (KindOptionsOf<T>).
  template <class T>
  T& Get(const std::string& kind) {
    return static_cast<KindOptionsOf<T>&>(*Find(kind)).value;
  }
  template <class T>
  const T& Get(const std::string& kind) const {
    return static_cast<const KindOptionsOf<T>&>(*Find(kind)).value;
  }
  template <class V>
  void Visit(V& v) {
    for (auto& [name, o] : all_) {
      KindOptions* opts = o.get();
      Erased section{[opts](FieldVisitor& f) { opts->Visit(f); }};
      v.Map(name.c_str(), section);
    }
  }

 private:
  KindOptions* Find(const std::string& kind) const;  // std::logic_error when it has none
  std::vector<std::pair<std::string, std::unique_ptr<KindOptions>>> all_;
};

struct TrainConfig {
  std::string style = "sad";          // happy, sad, hesitant or a style of your own
  std::string kind = "featurized";    // a registered cost kind (learn/cost_kind.h)
  std::vector<std::string> features;  // featurized; empty: DefaultFeatures(style)
  int labels = 16;                    // budget (paper: 16 happy, 16 sad, 15 hesitant)
  std::string strategy;               // a registered query strategy; empty: the kind's default
  uint64_t seed = 1;
  int batch = 4;        // queries per batch; the cost is refit after each batch
  double lambda = 1.0;  // C_style + lambda C_ssd
  int T = 10;
  double duration = 3.0;  // s
  QueryOptions queries;
  int ensemble = 1;       // neural: networks per update; featurized disagreement: committee size
  KindOptionSet options;  // featurized: the posterior; neural: the networks
  // Seeds the kind's model (the networks' initialization); not a file field: the runner
  // derives it per job.
  uint64_t model_seed = 1;

  static Rule LabelsRule() { return Rule::Range(1, 100000); }

  // What every style and kind of a run shares (an experiment file's top level, less its
  // per-kind strategies).
  template <class V>
  void VisitShared(V& v) {
    v("batch", batch, Rule::Range(1, 1000));
    v("lambda", lambda, Rule::NonNegative());
    v("T", T, Rule::Range(3, kMaxWaypoints));
    v("duration", duration, Rule::PositiveAtMost(kMaxDuration));
    v("ensemble", ensemble, Rule::Range(1, 100));
    options.Visit(v);
  }
  // Every field (the CLI's flags, Python's keyword arguments).
  template <class V>
  void Visit(V& v) {
    v("style", style);
    v.OneOf("kind", kind, CostKindChoices());
    v("features", features);
    v("labels", labels, LabelsRule());
    v.OneOf("strategy", strategy, QueryStrategyNames());
    v("seed", seed);
    VisitShared(v);
    v.Map("queries", queries);
  }

  // The checks that span fields, as "key: what was expected" (empty when fine): the kind and
  // strategy exist, what the kind needs (features it knows, an ensemble for active queries),
  // what active strategies need (at most 10 queries per batch, 2 motions per pool instance).
  std::string Validate() const;
  const LearnedCostKind& Kind() const;        // throws InputError("kind: ...") when unknown
  const QueryStrategy& Strategy() const;      // the named one or the kind's default
  std::string StrategyName() const;           // Strategy().name()
  std::vector<std::string> Features() const;  // features, or the style's defaults
};

}  // namespace stylecost
