#include "learn/style_cost.h"

#include "core/error.h"
#include "core/file_util.h"
#include "core/trajectory.h"

namespace stylecost {

const char* ToString(CostKind k) { return k == CostKind::kFeaturized ? "featurized" : "neural"; }

std::optional<CostKind> CostKindFromString(const std::string& s) {
  for (CostKind k : {CostKind::kFeaturized, CostKind::kNeural})
    if (s == ToString(k)) return k;
  return std::nullopt;
}

std::shared_ptr<const Cost> StyleCost::cost() const {
  if (featurized) return featurized;
  if (neural) return neural;
  throw std::logic_error("StyleCost: empty");
}

double StyleCost::Score(const WaypointStates& s) const {
  if (featurized) return featurized->weights().dot(featurized->Features(s));
  if (neural) return neural->Value(s);
  throw std::logic_error("StyleCost: empty");
}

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

std::vector<std::string> DefaultFeatures(const std::string& style) {
  if (style == "happy" || style == "sad") return {"radius", "height", "orientation"};
  return {"radius", "height", "orientation", "velocity"};
}

namespace {
nlohmann::json Vec(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}
}  // namespace

void SaveStyleCost(const std::string& path, const StyleCost& c,
                   const std::vector<std::string>& joint_names) {
  nlohmann::json j = {{"format", "stylecost.cost"}, {"version", 1},
                      {"kind", ToString(c.kind)},   {"style", c.style},
                      {"joint_names", joint_names}, {"training", c.training}};
  if (c.featurized) {
    j["T"] = c.featurized->T();
    j["features"] = c.featurized->feature_names();
    j["weights"] = Vec(c.featurized->weights());
    j["weight_labels"] = c.featurized->WeightLabels();
  } else if (c.neural) {
    const Mlp& m = c.neural->mlp();
    j["layers"] = m.sizes();
    j["activation"] = "tanh";
    j["params"] = Vec(m.params());
    j["input_mean"] = Vec(c.neural->input_mean());
    j["input_scale"] = Vec(c.neural->input_scale());
    j["output_scale"] = c.neural->output_scale();
    j["inputs"] = "x[t], x[t-1], t/(T-1), ee position (m), ee pointing direction";
  } else {
    throw std::logic_error("SaveStyleCost: empty cost");
  }
  WriteFileAtomic(path, j.dump(1) + "\n");
}

StyleCost LoadStyleCost(const std::string& path, std::shared_ptr<const RobotModel> robot) {
  const nlohmann::json j = ReadJsonFile(path);
  auto fail = [&](const std::string& field, const std::string& what) {
    throw InputError(path + ": " + field + ": " + what);
  };
  auto get = [&](const char* k) -> const nlohmann::json& {
    if (!j.is_object() || !j.contains(k)) throw InputError(path + ": missing field '" + k + "'");
    return j.at(k);
  };
  auto numbers = [&](const char* k) {
    const auto& v = get(k);
    if (!v.is_array()) fail(k, "expected an array of numbers");
    Eigen::VectorXd out(v.size());
    for (size_t i = 0; i < v.size(); ++i) {
      if (!v[i].is_number())
        fail(std::string(k) + "[" + std::to_string(i) + "]", "expected a number");
      out[i] = v[i].get<double>();
    }
    return out;
  };
  if (get("format") != "stylecost.cost") fail("format", "expected \"stylecost.cost\"");
  if (get("version") != 1) fail("version", "expected 1");
  StyleCost c;
  if (!get("kind").is_string()) fail("kind", "expected \"featurized\" or \"neural\"");
  const std::string kind = j["kind"].get<std::string>();
  if (!get("style").is_string()) fail("style", "expected a string");
  c.style = j["style"].get<std::string>();
  const auto& names = get("joint_names");
  if (!names.is_array() || names != nlohmann::json(robot->joint_names))
    fail("joint_names", "this cost was learned for joints " + names.dump() + ", the arm has " +
                            nlohmann::json(robot->joint_names).dump());
  if (j.contains("training")) c.training = j["training"];
  try {
    const auto k = CostKindFromString(kind);
    if (!k) fail("kind", "expected \"featurized\" or \"neural\", got \"" + kind + "\"");
    c.kind = *k;
    if (c.kind == CostKind::kFeaturized) {
      const auto& T = get("T");
      if (!T.is_number_integer() || T.get<long long>() < 3 || T.get<long long>() > kMaxWaypoints)
        fail("T", "expected an integer in [3, " + std::to_string(kMaxWaypoints) + "]");
      const auto& f = get("features");
      if (!f.is_array()) fail("features", "expected an array of feature names");
      std::vector<std::string> feats;
      for (size_t i = 0; i < f.size(); ++i) {
        if (!f[i].is_string()) fail("features", "expected an array of feature names");
        feats.push_back(f[i].get<std::string>());
        try {
          MakeFeature(feats.back());
        } catch (const InputError& e) {
          fail("features[" + std::to_string(i) + "]", e.what());
        }
      }
      c.featurized =
          std::make_shared<FeaturizedCost>(robot, feats, numbers("weights"), T.get<int>());
    } else {
      const auto& l = get("layers");
      if (!l.is_array()) fail("layers", "expected an array of layer sizes");
      std::vector<int> sizes;
      for (const auto& n : l) {
        if (!n.is_number_integer() || n.get<long long>() < 1 || n.get<long long>() > 10000)
          fail("layers", "expected an array of layer sizes from 1 to 10000");
        sizes.push_back(n.get<int>());
      }
      Mlp mlp(sizes, 0);
      const Eigen::VectorXd p = numbers("params");
      if (p.size() != mlp.num_params())
        fail("params", "expected " + std::to_string(mlp.num_params()) + " parameters for layers " +
                           l.dump() + ", got " + std::to_string(p.size()));
      mlp.set_params(p);
      const auto& os = get("output_scale");
      if (!os.is_number()) fail("output_scale", "expected a positive number");
      c.neural = std::make_shared<NeuralCost>(robot, mlp, numbers("input_mean"),
                                              numbers("input_scale"), os.get<double>());
    }
  } catch (const InputError& e) {
    const std::string msg = e.what();
    if (msg.rfind(path, 0) == 0) throw;
    throw InputError(path + ": " + msg);
  }
  return c;
}

}  // namespace stylecost
