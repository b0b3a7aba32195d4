// What the learning loop trains and how: one configuration with its fields listed once, in Visit
// (core/config_rule.h). Experiment files read VisitShared at their top level (styles overlay
// labels and features), `stylecost train` makes its flags from Visit (learn's CliIn in
// tools/cli/), Python's train() reads its keyword arguments through it, so the names and bounds
// are the same everywhere.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/config_rule.h"
#include "core/trajectory.h"
#include "learn/cost_kind.h"
#include "learn/posterior.h"
#include "learn/preferences.h"
#include "learn/queries.h"
#include "learn/query_strategy.h"

namespace stylecost {

// The featurized learner: a posterior over the weights (learn/posterior.h).
struct FeaturizedConfig {
  PosteriorOptions posterior;
  std::string estimate = "mean";  // the cost that plans: "mean" (direction) or "map"
  template <class V>
  void Visit(V& v) {
    posterior.Visit(v);
    v.OneOf("estimate", estimate, {"mean", "map"});
  }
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
  NeuralTrainOptions neural;  // neural.seed is not a field: callers derive it per job
  int ensemble = 1;  // neural: networks per update (different seeds, bootstrap resamples)
  FeaturizedConfig featurized;

  static Rule LabelsRule() { return Rule::Range(1, 100000); }

  // What every style and kind of a run shares (an experiment file's top level, less its
  // per-kind strategies).
  template <class V>
  void VisitShared(V& v) {
    v("batch", batch, Rule::Range(1, 1000));
    v("lambda", lambda, Rule::NonNegative());
    v("T", T, Rule::Range(3, kMaxWaypoints));
    v("duration", duration, Rule::PositiveAtMost(kMaxDuration));
    v.Map("neural", neural);
    v("ensemble", ensemble, Rule::Range(1, 100));
    v.Map("featurized", featurized);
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
  const LearnedCostKind& Kind() const;      // throws InputError("kind: ...") when unknown
  const QueryStrategy& Strategy() const;    // the named one or the kind's default
  std::string StrategyName() const;         // Strategy().name()
  std::vector<std::string> Features() const;  // features, or the style's defaults
};

}  // namespace stylecost
