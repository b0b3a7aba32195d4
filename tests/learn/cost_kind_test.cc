// learn/cost_kind and learn/query_strategy: the registries.
#include "learn/cost_kind.h"

#include <catch2/catch.hpp>

#include "learn/kinds/featurized.h"
#include "learn/query_strategy.h"

using namespace stylecost;

TEST_CASE("Cost kinds and strategies are found by name, and names are never taken twice") {
  CHECK(CostKindNames() == std::vector<std::string>{"featurized", "neural", "trajectory"});
  CHECK(CostKindChoices() == std::vector<std::string>{"featurized", "neural", "nn", "trajectory"});
  CHECK(FindCostKind("trajectory")->default_strategy() == "information_gain");
  CHECK(FindCostKind("nn") == FindCostKind("neural"));
  CHECK_FALSE(FindCostKind("ssd"));  // the baseline is not a learned kind
  CHECK(FindCostKind("featurized")->default_strategy() == "information_gain");
  CHECK(FindCostKind("featurized")->strategy_key() == "strategy");
  CHECK(FindCostKind("neural")->strategy_key() == "neural_strategy");
  CHECK(FindCostKind("featurized")->MakeOptions());
  CHECK_THROWS_AS(RegisterCostKind(MakeFeaturizedKind()), std::invalid_argument);
  CHECK_THROWS_AS(RegisterQueryStrategy(MakeRandomStrategy()), std::invalid_argument);
  CHECK(QueryStrategyList() == "random, information_gain, disagreement");
}
