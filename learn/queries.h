// Exploration queries (paper, Section II-D.2): the optimum x0 under the current cost and smooth
// variations x' = x0 + Delta, Delta = beta A^-1 Delta_0.
#pragma once

#include <Eigen/Core>
#include <random>
#include <vector>

#include "core/optimizer.h"

namespace stylecost {

// Delta_0 moves one interior waypoint (chosen uniformly) by `norm` rad in a uniformly random
// joint-space direction; A is the SSD Hessian restricted to the interior waypoints (second
// differences with the endpoints fixed), so A^-1 spreads the move smoothly over the
// trajectory; beta rescales so that ||Delta|| = ||Delta_0|| = norm (Frobenius, rad).
// Returns D x T with zero first and last columns.
Eigen::MatrixXd SmoothPerturbation(int D, int T, double norm, std::mt19937_64* rng);

struct QueryOptions {
  double norm = 0.6;        // rad, size of each perturbation
  double clearance = 0.01;  // m, required along the whole path of a variation
  int max_draws = 40;       // draws per variation before giving up
};

// `count` variations of x0, each within the joint limits and at least `clearance` from every
// obstacle along its dense path (re-drawn otherwise). Returns fewer when draws run out.
std::vector<Eigen::MatrixXd> Variations(const Eigen::MatrixXd& x0, int count, Planner* checker,
                                        const QueryOptions& o, std::mt19937_64* rng,
                                        int* redraws = nullptr);

}  // namespace stylecost
