// Learned style costs (learn/cost_kind.h) on executed motions, and their file: format
// "stylecost.cost", version 1 (JSON): kind, style, joint names and how it was trained, plus the
// kind's own fields (featurized: T, features and weights; neural: network sizes, parameters and
// input normalization).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "learn/cost_kind.h"
#include "sim/executor.h"

namespace stylecost {

// The states a cost reads from an executed motion: the tracked joints, end-effector positions
// and pointing directions sampled at the waypoint times.
WaypointStates TrackedStates(const TrackedMotion& m, const Eigen::Vector3d& base);

// Written atomically. Throws InputError on a bad path.
void SaveStyleCost(const std::string& path, const StyleCost& c,
                   const std::vector<std::string>& joint_names);
// Throws InputError naming the file and the field: wrong format or version, unknown kind, the
// kind's fields (an unknown feature, weights of the wrong size), joint names that differ from
// the robot's.
StyleCost LoadStyleCost(const std::string& path, std::shared_ptr<const RobotModel> robot);

}  // namespace stylecost
