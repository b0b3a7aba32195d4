#include "tools/cli/command_util.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "core/error.h"
#include "core/file_util.h"
#include "learn/query_pool.h"
#include "learn/style_cost.h"
#include "sim/mujoco_model.h"
#include "tasks/robot_file.h"
#include "tasks/yaml_util.h"

namespace fs = std::filesystem;

namespace stylecost {

namespace {

// A cost file's style cost, checked against the plan's T.
StyleCost LoadForPlan(const std::string& path, const RobotModel& robot, int T) {
  StyleCost style = LoadStyleCost(path, std::make_shared<RobotModel>(robot));
  const int learned_T = style.model->T();  // 0: any
  if (T > 0 && learned_T > 0 && learned_T != T)
    throw InputError(path + ": T: the " + style.kind_name() + " cost was learned for T = " +
                     std::to_string(learned_T) + " waypoints, but the plan has " +
                     std::to_string(T) + " (give --T " + std::to_string(learned_T) +
                     ", or learn the cost with --T " + std::to_string(T) + ")");
  return style;
}

}  // namespace

WeightedSumCost MakeCost(const std::string& name, const RobotModel& robot, double lambda, int T) {
  return MakeCostBlend({name}, robot, lambda, T).cost;
}

CostBlend MakeCostBlend(const std::vector<std::string>& specs, const RobotModel& robot,
                        double lambda, int T, const std::string& flag) {
  CostBlend b;
  if (specs.empty() || (specs.size() == 1 && specs[0] == "ssd")) {
    b.cost = PlanningCost(nullptr, 1.0);
    return b;
  }
  std::vector<std::pair<std::string, double>> parsed;  // file, weight
  b.lambda = lambda;
  for (const std::string& spec : specs) {
    const std::string ext = fs::path(spec).extension().string();
    if (ext == ".yaml" || ext == ".yml") {
      const BlendFile f = ReadBlendFile(spec);
      parsed.insert(parsed.end(), f.costs.begin(), f.costs.end());
      if (f.lambda) b.lambda = *f.lambda;
      continue;
    }
    std::string file = spec;
    double weight = 1;
    const size_t colon = spec.rfind(':');
    if (colon != std::string::npos && fs::path(spec.substr(0, colon)).extension() == ".json") {
      const std::string w = spec.substr(colon + 1);
      char* end = nullptr;
      weight = std::strtod(w.c_str(), &end);
      if (w.empty() || *end != '\0' || !std::isfinite(weight) || weight < 0)
        throw InputError(flag + ": " + spec +
                         ": expected FILE.json:WEIGHT with a weight >= 0, got '" + w + "'");
      file = spec.substr(0, colon);
    }
    if (file == "ssd")
      throw InputError(flag +
                       ": ssd is the base term (its weight is --lambda); give only cost "
                       "files beside it");
    if (fs::path(file).extension() != ".json")
      throw InputError(flag + ": unknown cost '" + spec +
                       "' (expected ssd, cost files FILE.json[:WEIGHT] or a blend file "
                       "BLEND.yaml)");
    parsed.push_back({file, weight});
  }
  std::vector<StyleCost> styles;
  for (const auto& fw : parsed) styles.push_back(LoadForPlan(fw.first, robot, T));
  std::vector<std::pair<const StyleCost*, double>> blend;
  for (size_t i = 0; i < styles.size(); ++i) blend.push_back({&styles[i], parsed[i].second});
  std::vector<std::string> terms;
  b.cost = BlendedCost(blend, b.lambda, &terms);
  for (size_t i = 0; i < styles.size(); ++i)
    b.files.push_back({{"file", parsed[i].first},
                       {"style", styles[i].style},
                       {"weight", parsed[i].second},
                       {"term", terms[i]}});
  b.styles = std::move(styles);
  return b;
}

BlendFile ReadBlendFile(const std::string& path) {
  const YamlReader y(path);
  const YAML::Node& root = y.root();
  y.ExpectMap(root, "", {"lambda", "costs"});
  BlendFile f;
  if (y.Has(root, "lambda")) {
    const double l = y.Number(root["lambda"], "lambda");
    if (!(l >= 0)) y.Fail(root["lambda"], "lambda", "expected a number >= 0");
    f.lambda = l;
  }
  const YAML::Node costs = y.Required(root, "", "costs");
  if (!costs.IsSequence() || costs.size() == 0)
    y.Fail(costs, "costs", "expected a list of {file, weight}, at least one");
  const fs::path dir = fs::path(path).parent_path();
  for (size_t i = 0; i < costs.size(); ++i) {
    const std::string key = "costs[" + std::to_string(i) + "]";
    const YAML::Node c = costs[i];
    y.ExpectMap(c, key, {"file", "weight"});
    std::string file = y.String(y.Required(c, key, "file"), key + ".file");
    if (fs::path(file).extension() != ".json")
      y.Fail(c["file"], key + ".file", "expected a cost file (.json), got '" + file + "'");
    if (fs::path(file).is_relative()) file = (dir / file).lexically_normal().string();
    const double w = y.Has(c, "weight") ? y.Number(c["weight"], key + ".weight") : 1.0;
    if (!(w >= 0)) y.Fail(c["weight"], key + ".weight", "expected a number >= 0");
    f.costs.push_back({file, w});
  }
  return f;
}

void WriteBlendFile(const std::string& path, const nlohmann::json& files, double lambda) {
  const fs::path dir = fs::absolute(fs::path(path)).parent_path();
  YAML::Emitter e;
  e << YAML::Comment("stylecost blend: C = sum_i weight_i C_i + lambda C_ssd") << YAML::Newline;
  e << YAML::BeginMap << YAML::Key << "lambda" << YAML::Value << lambda;
  e << YAML::Key << "costs" << YAML::Value << YAML::BeginSeq;
  for (const auto& f : files) {
    const fs::path file = fs::absolute(f["file"].get<std::string>()).lexically_normal();
    const fs::path rel = file.lexically_relative(dir);
    const bool inside = !rel.empty() && *rel.begin() != "..";
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "file" << YAML::Value
      << (inside ? rel.string() : file.string()) << YAML::Key << "weight" << YAML::Value
      << f["weight"].get<double>() << YAML::EndMap;
  }
  e << YAML::EndSeq << YAML::EndMap;
  WriteFileAtomic(path, std::string(e.c_str()) + "\n");
}

TrajectoryFile PlannedFile(const Task& task, const MujocoModel& model, const Instance& inst,
                           const WeightedSumCost& cost, const nlohmann::json& files, double lambda,
                           uint64_t seed, const SolveResult& r, const Trajectory& traj,
                           const std::string& path) {
  TrajectoryFile f;
  f.joint_names = model.world().robot.joint_names;
  f.trajectory = traj;
  f.provenance = {{"task", task.name},
                  {"task_file", task.file},
                  {"scene", SceneReference(task.scene_path, path)},
                  {"robot", RobotReference(model.robot_spec(), path)},
                  {"instance", inst.name},
                  {"split", inst.split},
                  {"cost", cost.Describe()},
                  {"seed", seed},
                  {"result", ToJson(r)}};
  if (files.size() == 1) f.provenance["cost_file"] = files[0]["file"];
  if (files.size() > 1) f.provenance["cost_files"] = files;
  if (!files.empty()) f.provenance["lambda"] = lambda;
  return f;
}

double Median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5))];
}

}  // namespace stylecost
