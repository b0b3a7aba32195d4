// A toy cost kind and a toy query strategy, each one file (tests/learn/registry_test.cc registers
// them, one line each, and trains with them through YAML and the CLI).
#pragma once

#include <memory>

#include "learn/cost_kind.h"
#include "learn/query_strategy.h"

namespace stylecost::test {

std::shared_ptr<const LearnedCostKind> MakeToyHeightKind();      // "toy_height"
std::shared_ptr<const QueryStrategy> MakeUncertaintyStrategy();  // "uncertainty"

}  // namespace stylecost::test
