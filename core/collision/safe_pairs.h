// Self pairs that can never come close: proved over the joint limits by branch and bound.
#pragma once

#include <string>
#include <vector>

#include "core/world.h"

namespace stylecost {

struct SafePairOptions {
  double clearance = 0.02;      // m: prove the distance stays above this
  double limit_slack = 0.05;    // rad: the ranges are widened by this (spline overshoot)
  int max_joints = 4;           // pairs with more joints between their bodies are not tried
  int max_evaluations = 20000;  // per pair; a pair not proved within them keeps its rows
};

// Per pair of world.pairs: 1 if no configuration within the joint limits (widened by
// limit_slack) brings it within `clearance`. Only arm-arm pairs of capsules and spheres on one
// chain are tried: their distance depends only on the joints between the two bodies, and moving
// joint i by d moves the distal shape's points by at most U_i |d| (U_i: the chain's link lengths
// from i's axis out to the shape, plus its bounding radius). So over a box of those joints the
// distance is at least the exact distance at its centre minus sum_i U_i times the box's half
// width in i; boxes are split, worst bound first, until every bound exceeds the clearance
// (proved) or a centre is within it (not safe). Memoized per robot geometry and options.
std::vector<char> PairsNeverWithin(const CollisionWorld& world, const SafePairOptions& options);

}  // namespace stylecost
