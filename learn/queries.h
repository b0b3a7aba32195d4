// Exploration queries (paper, Section II-D.2): the optimum x0 under the current cost and smooth
// variations x' = x0 + Delta, Delta = beta A^-1 Delta_0.
#pragma once

#include <Eigen/Core>
#include <random>
#include <utility>
#include <vector>

#include "core/config_rule.h"
#include "core/planning/optimizer.h"

namespace stylecost {

// Delta_0 moves one interior waypoint (chosen uniformly) by `norm` rad in a uniformly random
// joint-space direction; A is the SSD Hessian restricted to the interior waypoints (second
// differences with the endpoints fixed), so A^-1 spreads the move smoothly over the
// trajectory; beta rescales so that ||Delta|| = ||Delta_0|| = norm (Frobenius, rad).
// Returns D x T with zero first and last columns.
Eigen::MatrixXd SmoothPerturbation(int D, int T, double norm, std::mt19937_64* rng);

// The same path at another speed profile: waypoint i moves to the path point (interpolation.h)
// at phase (T - 1) g(i / (T - 1)), g(u) = u + sum_k a_k sin(pi k u) / (pi k), k = 1..3, with
// random a_k scaled so that sum |a_k| = `strength` (< 1, so g' >= 1 - strength > 0: monotone,
// the ends fixed). Step lengths (the velocity features) then vary step by step, which smooth
// joint-space perturbations only do together.
Eigen::MatrixXd Retime(const Eigen::MatrixXd& x, double strength, std::mt19937_64* rng);

struct QueryOptions {
  double norm = 0.6;  // rad, size of each perturbation (the paper's batches, held-out pools)
  // rad, the size of the active pools' variations (information_gain, disagreement): larger
  // differences get answers that say more per label (learn/README.md, measured).
  double pool_norm = 1.2;
  double clearance = 0.01;  // m, required along the whole path of a variation
  int max_draws = 40;       // draws per variation before giving up
  // random: the paper's pairs of x0 and its variations. information_gain / disagreement: a pool
  // of `candidates` executed motions per batch (x0 and variations on `instances` training
  // instances), every pair within an instance a candidate, the batch picked by joint information
  // over the learner's members (learn/query_selection.h).
  // The strategy itself is TrainConfig::strategy (learn/train_config.h); an experiment file
  // names one per cost kind here (queries.strategy, queries.neural_strategy).
  int candidates = 48;  // motions in a batch's pool
  int instances = 4;    // training instances a pool spans (the batch's and the next ones)
  // Active pools: the fraction of variations that are also retimed (Retime, sum |a_k| drawn
  // uniformly in [0.2, 0.8]). The paper's random batches and held-out pools never are.
  double retime = 0.5;
  template <class V>
  void Visit(V& v) {
    v("candidates", candidates, Rule::AtLeast(2));
    v("instances", instances, Rule::AtLeast(1));
    v("norm", norm, Rule::Positive());
    v("pool_norm", pool_norm, Rule::Positive());
    v("clearance", clearance, Rule::NonNegative());
    v("max_draws", max_draws, Rule::AtLeast(1));
    v("retime", retime, Rule::Probability());
  }
};

// `count` variations of x0, each within the joint limits and at least `clearance` from every
// obstacle along its dense path (re-drawn otherwise). Returns fewer when draws run out. With
// `active` (active pools), they are o.pool_norm in size (o.norm otherwise) and a fraction
// o.retime of them are also retimed.
std::vector<Eigen::MatrixXd> Variations(const Eigen::MatrixXd& x0, int count, Planner* checker,
                                        const QueryOptions& o, std::mt19937_64* rng,
                                        int* redraws = nullptr, bool active = false);

// The queries over the motions {x0, x'_1, ..., x'_n} (index 0 is x0, k is x'_k), as the paper
// pairs them: (x0, x'_1), (x'_1, x'_2), (x0, x'_3), (x'_3, x'_4), ...; n pairs for n variations.
// The learning loop and the held-out pool both pair this way.
std::vector<std::pair<int, int>> QueryPairs(int variations);

}  // namespace stylecost
