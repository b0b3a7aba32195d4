// The learner side of bench-queries (tools/bench/bench_queries.cc): a learned cost kind trained
// by the loop against a built-in simulated rater and held out on planned, executed pairs of the
// held-out instances; the pretrained bodies of its "...+pretrained" learners.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tools/cli/commands.h"

namespace stylecost {

struct QueryBenchRun {
  std::string name, setting, strategy;  // setting: happy_sad, hesitant, or LEARNER/STYLE
  int seed = 0;
};

inline bool IsLearnerSetting(const std::string& setting) {
  return setting.find('/') != std::string::npos;
}

// One learner run: its held-out accuracy after each batch (runs/NAME.json's content).
nlohmann::json LearnerRun(const BenchQueriesArgs& a, const QueryBenchRun& run);

// Pretrains the bodies that the "+pretrained" learners' runs need, in a job pool (OUT/bodies/).
void PrepareBodies(const BenchQueriesArgs& a, const std::vector<std::string>& styles);

}  // namespace stylecost
