// The one factory of raters: a RaterConfig (experiment file or `stylecost train` flags) and what
// the job adds (style, seed, run directory) give a simulated, external or human Rater.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "learn/raters.h"

namespace stylecost {

struct RaterSetup {
  std::string style;    // "sad"
  TraitWeights traits;  // what a simulated rater sees
  uint64_t seed = 1;    // simulated: per-answer streams derive from it
  // human only: the run directory (videos, people.sqlite), the job ("sad_featurized"), the
  // undo window (s) and where status lines go.
  std::string run_dir, job;
  double undo_window_s = 1.0;
  std::function<void(const std::string&)> progress;
};

// Throws InputError naming `field` (e.g. "styles[1].rater" or "--rater") when the configuration
// cannot make a rater (an external rater without a command, a person without a run directory).
std::unique_ptr<Rater> MakeRater(const RaterConfig& c, const RaterSetup& s,
                                 const std::string& field);

}  // namespace stylecost
