// Motion pools the benchmarks label with simulated raters: the paper's queries on task instances,
// and the labelled pools that pretrain neural bodies (issue 25, item 3).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "learn/preferences.h"
#include "learn/training_scenes.h"
#include "sim/executor.h"

namespace stylecost {

// The paper's queries on every listed instance of the scenes (`train`): x0 under SSD and `vars`
// variations, executed; their states, and the pairs (QueryPairs) as indices into them.
std::vector<WaypointStates> PaperPoolStates(const std::vector<TrainingScene>& scenes, int vars,
                                            uint64_t seed, std::vector<std::pair<int, int>>* pairs,
                                            std::vector<TrackedMotion>* tracked);

// One pool of the paper's queries on the training instances (about `labels` pairs), executed.
struct LabelPool {
  std::vector<WaypointStates> states;
  std::vector<TrackedMotion> tracked;
  std::vector<std::pair<int, int>> pairs;
};
LabelPool TrainingLabelPool(int labels, uint64_t seed);

// Each style's answers to the pool from its built-in simulated rater (beta 5, lapse 0.05, as the
// benchmark's learners get), drawn from `seed`: what a lab that has labelled other styles holds.
std::vector<std::pair<std::string, std::vector<LabeledPair>>> SimulatedStyleLabels(
    const LabelPool& pool, const std::vector<std::string>& styles, uint64_t seed);

}  // namespace stylecost
