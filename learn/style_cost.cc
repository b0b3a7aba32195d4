#include "learn/style_cost.h"

#include "core/error.h"
#include "core/file_util.h"

namespace stylecost {

WaypointStates TrackedStates(const TrackedMotion& m, const Eigen::Vector3d& base) {
  WaypointStates s;
  const int T = static_cast<int>(m.waypoint_ee.size());
  s.q = m.waypoint_q;
  s.position.resize(3, T);
  s.direction.resize(3, T);
  for (int t = 0; t < T; ++t) {
    s.position.col(t) = m.waypoint_ee[t].position;
    s.direction.col(t) = m.waypoint_ee[t].direction;
  }
  s.base = base;
  return s;
}

void SaveStyleCost(const std::string& path, const StyleCost& c,
                   const std::vector<std::string>& joint_names) {
  if (!c.kind || !c.model) throw std::logic_error("SaveStyleCost: empty cost");
  nlohmann::json j = {{"format", "stylecost.cost"}, {"version", 1},
                      {"kind", c.kind->name()},     {"style", c.style},
                      {"joint_names", joint_names}, {"training", c.training}};
  c.kind->Save(c, &j);
  WriteFileAtomic(path, j.dump(1) + "\n");
}

StyleCost LoadStyleCost(const std::string& path, std::shared_ptr<const RobotModel> robot) {
  const nlohmann::json j = ReadJsonFile(path);
  const CostFileFields f(j, path);
  if (f.Get("format") != "stylecost.cost") f.Fail("format", "expected \"stylecost.cost\"");
  if (f.Get("version") != 1) f.Fail("version", "expected 1");
  std::string kinds = "expected ";  // "featurized" or "neural"
  const std::vector<std::string> all = CostKindNames();
  for (size_t i = 0; i < all.size(); ++i)
    kinds += (i == 0 ? "" : i + 1 == all.size() ? " or " : ", ") + ("\"" + all[i] + "\"");
  if (!f.Get("kind").is_string()) f.Fail("kind", kinds);
  const std::string kind = j["kind"].get<std::string>();
  if (!f.Get("style").is_string()) f.Fail("style", "expected a string");
  const auto& names = f.Get("joint_names");
  if (!names.is_array() || names != nlohmann::json(robot->joint_names))
    f.Fail("joint_names", "this cost was learned for joints " + names.dump() + ", the arm has " +
                              nlohmann::json(robot->joint_names).dump());
  const LearnedCostKind* k = FindCostKind(kind);
  if (!k || k->name() != kind) f.Fail("kind", kinds + ", got \"" + kind + "\"");
  StyleCost c;
  try {
    c = k->Make(j["style"].get<std::string>(), k->Load(f, robot));
  } catch (const InputError& e) {
    const std::string msg = e.what();
    if (msg.rfind(path, 0) == 0) throw;
    throw InputError(path + ": " + msg);
  }
  if (j.contains("training")) {
    if (!j["training"].is_object())
      throw InputError(path + ": training: expected an object (how the cost was learned), got " +
                       j["training"].type_name());
    c.training = j["training"];
  }
  return c;
}

}  // namespace stylecost
