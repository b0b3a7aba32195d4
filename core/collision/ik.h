// Inverse kinematics of the end-effector site: damped least squares from a seed, then again
// from the seed along the straight line of hand poses from its own, then from seeded random
// restarts that widen around the seed; accepts a solution only within joint limits and with
// clearance. A solution from the seed ends the search; of the restarts' the nearest to the
// seed (largest joint change) of the first `candidates`.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "core/collision/collision.h"

namespace stylecost {

// Target pose of the end-effector site (world frame). Orientation: a full quaternion, or only
// the pointing direction (site z axis), leaving roll about it free, or nothing.
struct EeTarget {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m
  std::optional<Eigen::Quaterniond> orientation;       // site frame in world
  std::optional<Eigen::Vector3d> direction;            // unit
};

struct IkOptions {
  int max_attempts = 60;         // seed first, then random restarts
  int max_iterations = 400;      // per attempt
  double position_tol = 1e-4;    // m
  double angle_tol = 1e-3;       // rad
  double min_clearance = 0.02;   // m, to every obstacle and non-adjacent link
  int candidates = 4;            // restarts' solutions compared (the nearest to the seed wins)
  bool take_seed_branch = true;  // false: a solution from the seed is one candidate among them
};

struct IkResult {
  bool success = false;
  Eigen::VectorXd q;          // best configuration found
  double position_error = 0;  // m
  double angle_error = 0;     // rad
  double clearance = 0;       // m
  int attempts = 0;
  bool on_seed_branch = false;             // q came from the seed (its branch), not from a restart
  std::string message;                     // why it failed, for a person
  std::vector<Eigen::VectorXd> solutions;  // every solution found, in order (q among them)
};

// `rng` draws restart configurations (seeded by the caller for reproducibility).
IkResult SolveIk(CollisionChecker* checker, const EeTarget& target, const Eigen::VectorXd& seed,
                 std::mt19937_64* rng, const IkOptions& options);

}  // namespace stylecost
