// The paper's two user studies (Section III) with simulated participants.
//
// A participant sees a motion's style intensity for each rated style r as
//   z_r(x) = -(score_r(x) - mean_r) / sd_r,
// the rater's score (lower = more of the style) standardized over every stimulus of the run, as
// a person calibrates a rating scale on the videos they are shown. Participant i has a
// rationality beta_i (log-uniform in [beta_min, beta_max]), a lapse rate and a scale offset b_i:
//   7-point rating:  clamp(round(4 + 1.5 (z + e / beta_i) + b_i), 1, 7), e ~ standard logistic;
//                    with probability lapse, uniform on 1..7.
//   forced choice:   P(k) proportional to exp(beta_i z_k) (Boltzmann); lapse: uniform.
//   ranking:         Plackett-Luce with utilities beta_i z (Gumbel-max); lapse: uniform order.
// Study 1 (task between subjects, participant p sees task p mod #tasks): for each style and
// held-out instance the group {featurized, neural, SSD}; rate every motion on every style;
// choose the most [style] one. Study 2 (all within): for each task instance and learned cost
// type, the motions of every style with that cost plus SSD; rank them for each style. The
// ranking score is flipped so that higher is better (first of n scores n).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "learn/runner/experiment_config.h"

namespace stylecost {

struct Stimulus {
  std::string task, instance;
  std::string style;          // the style its cost was learned for; "" for SSD
  std::string cost;           // featurized | neural | ssd
  std::vector<double> score;  // per rated style, the simulated rater's score (lower = more)
};

struct Participant {
  int id = 0;
  double beta = 1, lapse = 0, bias = 0;
  bool careless = false;       // answers at random (lapse 1): ParticipantConfig::random_fraction
  bool misses_checks = false;  // attentive, but fails each catch trial with 1/2
  int checks_failed = 0;       // of the catch trials (a lapse answers one of two at random)
  bool excluded = false;       // checks_failed >= the exclusion rule's
};
std::vector<Participant> MakeParticipants(int n, const ParticipantConfig& c, uint64_t seed);

struct RatingRow {  // Study 1
  int participant;
  std::string task, instance, group_style;  // the style of the group the motion was shown in
  std::string cost, motion_style, rated_style;
  int rating;  // 1..7
};
struct ChoiceRow {  // Study 1 forced choice
  int participant;
  std::string task, instance, style, chosen_cost;
};
struct RankRow {  // Study 2
  int participant;
  std::string task, instance, set_cost, ranked_style, motion_cost, motion_style;
  int position;  // 1 = most [ranked_style]
  int score;     // n + 1 - position
};

struct StudyResult {
  std::vector<Participant> study1_participants, study2_participants;
  std::vector<RatingRow> ratings;
  std::vector<ChoiceRow> choices;
  std::vector<RankRow> ranks;
  std::vector<double> mean, sd;  // per rated style: standardization over the stimuli
};

// stimuli: for every task instance, one SSD stimulus and one per (style, learned cost).
StudyResult RunStudies(const std::vector<std::string>& styles,
                       const std::vector<std::string>& learned_costs,
                       const std::vector<std::string>& tasks, const std::vector<Stimulus>& stimuli,
                       int study1_participants, int study2_participants,
                       const ParticipantConfig& pc, uint64_t seed, int catch_trials = 0,
                       int exclude_after_failed = 2);

// The rows of the participants not excluded (each study's own ids); the participant lists stay
// whole (with their excluded flags).
StudyResult Included(const StudyResult& r);

}  // namespace stylecost
