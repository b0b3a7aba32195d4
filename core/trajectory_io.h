// Trajectory files (JSON): joint names, waypoint times (s), waypoints (radians, one array of D
// values per waypoint), duration, and where the trajectory came from (task, instance, cost,
// solve result: core/planning/optimizer.h ToJson). Format "stylecost.trajectory", version 1.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/trajectory.h"

namespace stylecost {

struct TrajectoryFile {
  std::vector<std::string> joint_names;
  Trajectory trajectory;
  nlohmann::json provenance = nlohmann::json::object();  // task, instance, cost, seed, result
};

// Writes atomically (temporary file, then rename).
void WriteTrajectoryFile(const std::string& path, const TrajectoryFile& f);
// Throws InputError naming the file and the field: missing keys, wrong types, ragged or
// non-finite waypoints, non-positive duration, fewer than 3 waypoints.
TrajectoryFile ReadTrajectoryFile(const std::string& path);

}  // namespace stylecost
