// learn/train_config: the checks that span fields, the kind's default strategy, and each kind's
// options copied with the configuration.
#include "learn/train_config.h"

#include <catch2/catch.hpp>

#include "learn/kinds/featurized.h"
#include "learn/kinds/neural.h"

using namespace stylecost;

TEST_CASE("TrainConfig: defaults valid, and every cross-field rule names its key") {
  TrainConfig c;
  CHECK(c.Validate().empty());
  CHECK(c.StrategyName() == "information_gain");  // the featurized kind's default
  c.kind = "nn";                                  // an alias
  CHECK(c.Kind().name() == "neural");
  CHECK(c.StrategyName() == "random");
  CHECK(c.Validate().empty());
  c.strategy = "disagreement";
  CHECK(c.Validate().rfind("ensemble: disagreement queries for the neural cost need", 0) == 0);
  c.ensemble = 3;
  CHECK(c.Validate().empty());
  c.batch = 11;
  CHECK(c.Validate() == "batch: disagreement chooses at most 10 queries per batch, got 11");
  c.strategy = "random";  // the paper's batches have no pool
  CHECK(c.Validate().empty());
  c = TrainConfig();
  c.queries.candidates = 7;  // 4 instances need 8
  CHECK(c.Validate().rfind("queries.candidates: expected at least 2 motions per pool instance",
                           0) == 0);
  c = TrainConfig();
  c.features = {"height", "elegance"};
  CHECK(c.Validate().rfind("features[1]: ", 0) == 0);
  c = TrainConfig();
  c.strategy = "magic";
  CHECK(c.Validate().rfind("strategy: expected one of random, information_gain", 0) == 0);
  c = TrainConfig();
  c.labels = 0;
  CHECK(c.Validate() == "labels: expected an integer in [1, 100000], got 0");
  c = TrainConfig();
  c.kind = "quadratic";
  CHECK(c.Validate().rfind("kind: expected one of featurized, neural", 0) == 0);
  CHECK_THROWS(c.Kind());
}

TEST_CASE("TrainConfig: each kind's options are its own and copied deeply") {
  TrainConfig a;
  NeuralOptions(a).steps = 17;
  FeaturizedOptions(a).estimate = "map";
  TrainConfig b = a;
  NeuralOptions(b).steps = 99;
  FeaturizedOptions(b).posterior.samples = 50;
  CHECK(NeuralOptions(a).steps == 17);
  CHECK(NeuralOptions(b).steps == 99);
  CHECK(FeaturizedOptions(b).estimate == "map");
  CHECK(FeaturizedOptions(a).posterior.samples == PosteriorOptions{}.samples);
  a = b;
  CHECK(NeuralOptions(a).steps == 99);
  NeuralOptions(b).steps = 5;
  CHECK(NeuralOptions(a).steps == 99);
}
