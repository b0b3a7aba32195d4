// The held-out pool: SSD motions on every held-out instance and variations of them, executed in
// MuJoCo; each style's noise-free rater labels its pairs (the lower score wins). These pairs give
// the learning curves and the held-out preference accuracy; the SSD motions are the baseline
// of the evaluation and the studies.
#pragma once

#include <vector>

#include "learn/preferences.h"
#include "learn/runner/scenes.h"

namespace stylecost {

struct HeldOutPool {
  std::vector<Motion> ssd;                      // per held-out instance, in scene order
  std::vector<std::vector<LabeledPair>> pairs;  // per style (ties dropped)
  size_t pool_pairs = 0;                        // pairs before labelling
  double seconds = 0;
};

// Throws InputError when the SSD baseline cannot be planned on a held-out instance.
HeldOutPool BuildHeldOutPool(const ExperimentConfig& c, const RunScenes& scenes);

}  // namespace stylecost
