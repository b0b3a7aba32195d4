#include "core/trajectory_io.h"

#include <cmath>

#include "core/error.h"
#include "core/file_util.h"

namespace stylecost {

void WriteTrajectoryFile(const std::string& path, const TrajectoryFile& f) {
  const Trajectory& t = f.trajectory;
  nlohmann::json wp = nlohmann::json::array();
  for (int i = 0; i < t.num_waypoints(); ++i) {
    std::vector<double> col(t.waypoints.col(i).data(), t.waypoints.col(i).data() + t.dof());
    wp.push_back(col);
  }
  nlohmann::json j = {
      {"format", "stylecost.trajectory"}, {"version", 1},         {"joint_names", f.joint_names},
      {"duration_s", t.duration},         {"times_s", t.times()}, {"waypoints_rad", wp}};
  for (auto it = f.provenance.begin(); it != f.provenance.end(); ++it) j[it.key()] = it.value();
  WriteFileAtomic(path, j.dump(2) + "\n");
}

TrajectoryFile ReadTrajectoryFile(const std::string& path) {
  const nlohmann::json j =
      ReadJsonFile(path, "(waypoints must be finite numbers: NaN and Infinity are not JSON)");
  auto field = [&](const char* k) -> const nlohmann::json& {
    if (!j.is_object() || !j.contains(k)) throw InputError(path + ": missing field '" + k + "'");
    return j.at(k);
  };
  if (field("format") != "stylecost.trajectory")
    throw InputError(path + ": format: expected \"stylecost.trajectory\"");
  if (!field("version").is_number_integer() || field("version").get<int>() != 1)
    throw InputError(path + ": version: expected 1");
  TrajectoryFile f;
  const auto& names = field("joint_names");
  if (!names.is_array()) throw InputError(path + ": joint_names: expected an array of strings");
  for (const auto& n : names) {
    if (!n.is_string()) throw InputError(path + ": joint_names: expected an array of strings");
    f.joint_names.push_back(n.get<std::string>());
  }
  const auto& dur = field("duration_s");
  if (!dur.is_number()) throw InputError(path + ": duration_s: expected a number of seconds");
  f.trajectory.duration = dur.get<double>();
  if (!(f.trajectory.duration > 0))
    throw InputError(path + ": duration_s: expected a positive number of seconds, got " +
                     dur.dump());
  const auto& wp = field("waypoints_rad");
  if (!wp.is_array()) throw InputError(path + ": waypoints_rad: expected an array of waypoints");
  const int D = static_cast<int>(f.joint_names.size());
  f.trajectory.waypoints.resize(D, wp.size());
  for (size_t t = 0; t < wp.size(); ++t) {
    const auto& w = wp[t];
    if (!w.is_array() || static_cast<int>(w.size()) != D)
      throw InputError(path + ": waypoints_rad[" + std::to_string(t) + "]: expected " +
                       std::to_string(D) + " joint values (one per joint name)");
    for (int d = 0; d < D; ++d) {
      if (!w[d].is_number())
        throw InputError(path + ": waypoints_rad[" + std::to_string(t) + "][" + std::to_string(d) +
                         "]: expected a number");
      f.trajectory.waypoints(d, t) = w[d].get<double>();
    }
  }
  f.trajectory.Validate(path);
  // times_s is written for readers; waypoints are equally spaced in time, so it must say so.
  if (j.contains("times_s")) {
    const auto& ts = j["times_s"];
    const int T = f.trajectory.num_waypoints();
    if (!ts.is_array() || static_cast<int>(ts.size()) != T)
      throw InputError(path + ": times_s: expected " + std::to_string(T) +
                       " times, one per waypoint (or leave the field out)");
    for (int t = 0; t < T; ++t) {
      const double want = f.trajectory.time(t);
      if (!ts[t].is_number() || !(std::abs(ts[t].get<double>() - want) <= 1e-6 * (1 + want)))
        throw InputError(path + ": times_s[" + std::to_string(t) + "]: expected " +
                         std::to_string(want) +
                         " s (waypoints are equally spaced over duration_s; "
                         "leave times_s out or fix it), got " +
                         ts[t].dump());
    }
  }
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& k = it.key();
    if (k != "format" && k != "version" && k != "joint_names" && k != "duration_s" &&
        k != "times_s" && k != "waypoints_rad")
      f.provenance[k] = it.value();
  }
  return f;
}

}  // namespace stylecost
