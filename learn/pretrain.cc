#include "learn/pretrain.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <optional>

#include "core/error.h"
#include "core/file_util.h"
#include "learn/cost_kind.h"
#include "learn/label_log.h"
#include "learn/style_cost.h"
#include "learn/training_scenes.h"
#include "sim/executor.h"
#include "tasks/robot_file.h"

namespace stylecost {
namespace {

constexpr const char* kFormat = "stylecost-neural-body";

std::vector<double> ToStd(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

// D x T waypoints from a log line's list of T lists of D angles (rad).
Eigen::MatrixXd LoggedWaypoints(const nlohmann::json& w, int D, const std::string& where,
                                const char* key) {
  if (!w.is_array() || w.size() < 2)
    throw InputError(where + ": " + key + ": expected a list of at least 2 waypoints");
  Eigen::MatrixXd x(D, w.size());
  for (size_t t = 0; t < w.size(); ++t) {
    if (!w[t].is_array() || static_cast<int>(w[t].size()) != D)
      throw InputError(where + ": " + key + "[" + std::to_string(t) + "]: expected " +
                       std::to_string(D) + " joint angles (rad), the task's arm");
    for (int j = 0; j < D; ++j) {
      if (!w[t][j].is_number() || !std::isfinite(w[t][j].get<double>()))
        throw InputError(where + ": " + key + "[" + std::to_string(t) + "]: expected numbers");
      x(j, t) = w[t][j].get<double>();
    }
  }
  return x;
}

}  // namespace

void WriteNeuralBody(const NeuralBody& b, const std::string& path, const nlohmann::json& about) {
  const nlohmann::json j = {{"format", kFormat},
                            {"version", 1},
                            {"layers", b.net.sizes()},
                            {"activation", "tanh"},
                            {"outputs", b.outputs},
                            {"styles", b.styles},
                            {"pairs", b.pairs},
                            {"input_set", b.inputs},
                            {"context", b.context},
                            {"training_accuracy", b.training_accuracy},
                            {"input_mean", ToStd(b.input_mean)},
                            {"input_scale", ToStd(b.input_scale)},
                            {"params", ToStd(b.net.params())},
                            {"training", about}};
  WriteFileAtomic(path, j.dump() + "\n");
}

NeuralBody ReadNeuralBody(const std::string& path) {
  const nlohmann::json j = ReadJsonFile(path, "a pretrained neural body (stylecost pretrain)");
  const CostFileFields in(j, path);
  if (!j.is_object() || !j.contains("format") || j["format"] != kFormat)
    in.Fail("format", std::string("expected \"") + kFormat +
                          "\" (a file written by stylecost pretrain; a cost file is not a body)");
  if (in.Get("version") != 1) in.Fail("version", "expected 1");
  NeuralBody b;
  const auto& l = in.Get("layers");
  std::vector<int> sizes;
  if (l.is_array())
    for (const auto& n : l) {
      if (!n.is_number_integer() || n.get<long long>() < 1 || n.get<long long>() > 10000) {
        sizes.clear();
        break;
      }
      sizes.push_back(n.get<int>());
    }
  if (sizes.size() < 3)
    in.Fail("layers", "expected at least 3 layer sizes (inputs, hidden..., outputs), 1 to 10000");
  const auto& styles = in.Get("styles");
  if (!styles.is_array() || styles.empty())
    in.Fail("styles", "expected a non-empty array of style names");
  for (const auto& s : styles) {
    if (!s.is_string()) in.Fail("styles", "expected style names (strings)");
    b.styles.push_back(s.get<std::string>());
  }
  const auto& outputs = in.Get("outputs");
  if (!outputs.is_number_integer() || outputs.get<long long>() < 1 ||
      sizes.back() != outputs.get<long long>() * static_cast<long long>(b.styles.size()))
    in.Fail("outputs", "expected the outputs per style: layers' last size (" +
                           std::to_string(sizes.back()) + ") over the " +
                           std::to_string(b.styles.size()) + " styles");
  b.outputs = outputs.get<int>();
  if (in.Has("pairs") && !(in.Get("pairs").is_array() && in.Get("pairs").empty())) {
    const auto& p = in.Get("pairs");
    if (!p.is_array() || p.size() != b.styles.size())
      in.Fail("pairs", "expected one pair count per style");
    for (const auto& n : p) {
      if (!n.is_number_integer()) in.Fail("pairs", "expected integers");
      b.pairs.push_back(n.get<int>());
    }
  }
  const auto& is = in.Get("input_set");
  if (!is.is_string() || (is != "paper" && is != "motion"))
    in.Fail("input_set", "expected \"paper\" or \"motion\"");
  b.inputs = is.get<std::string>();
  const auto& c = in.Get("context");
  if (!c.is_number_integer() || (c != 2 && c != 3)) in.Fail("context", "expected 2 or 3");
  b.context = c.get<int>();
  if (in.Has("activation") && in.Get("activation") != "tanh")
    in.Fail("activation", "expected \"tanh\"");
  b.net = Mlp(sizes, 0);
  const Eigen::VectorXd p = in.Numbers("params");
  if (p.size() != b.net.num_params())
    in.Fail("params", "expected " + std::to_string(b.net.num_params()) + " parameters for layers " +
                          l.dump() + ", got " + std::to_string(p.size()));
  b.net.set_params(p);
  b.input_mean = in.Numbers("input_mean");
  b.input_scale = in.Numbers("input_scale");
  for (const auto& [key, v] :
       {std::pair<const char*, const Eigen::VectorXd*>{"input_mean", &b.input_mean},
        {"input_scale", &b.input_scale}})
    if (v->size() != sizes.front())
      in.Fail(key, "expected " + std::to_string(sizes.front()) + " values (layers[0]), got " +
                       std::to_string(v->size()));
  if ((b.input_scale.array() <= 0).any()) in.Fail("input_scale", "expected positive numbers");
  if (in.Has("training_accuracy") && in.Get("training_accuracy").is_number())
    b.training_accuracy = in.Get("training_accuracy").get<double>();
  return b;
}

LoggedPairs LoggedStylePairs(
    const std::vector<std::string>& logs, const std::vector<std::string>& styles,
    const std::function<void(const std::string& log, size_t pairs)>& progress) {
  LoggedPairs result;
  auto& out = result.styles;
  // By task and robot (a line's "robot"; logs without one are the default robot's).
  std::map<std::pair<std::string, std::string>, std::shared_ptr<const MujocoModel>> scenes;
  int dof = 0;
  std::string arm;  // the first line's robot: a body is learned on one arm
  for (const std::string& log : logs) {
    if (!PathExists(log)) throw InputError(log + ": no such label log");
    size_t pairs = 0;
    for (const auto& [id, line] : ReadLabelLog(log, /*repair=*/false)) {
      const std::string where = log + ":" + line["log_line"].dump();
      const std::string style = line.value("style", "");
      if (style.empty()) throw InputError(where + ": style: expected the style's name");
      if (!styles.empty() && std::find(styles.begin(), styles.end(), style) == styles.end())
        continue;
      if (!line.contains("a_waypoints_rad") || !line.contains("b_waypoints_rad")) {
        ++result.skipped;
        continue;
      }
      const std::string task = line.value("task", "");
      if (task.empty()) throw InputError(where + ": task: expected the task's name");
      const std::string robot = line.value("robot", std::string(kDefaultRobot));
      if (arm.empty()) arm = robot;
      if (robot != arm)
        throw InputError(where + ": robot: '" + robot + "', the logs before it '" + arm +
                         "'; a body is learned on one arm");
      auto& model = scenes[{task, robot}];
      if (!model) {
        try {
          model = LoadTrainingScenes({task}, {}, PlannerOptions{}, "task", robot).front().model;
        } catch (const InputError& e) {
          throw InputError(where + ": " + e.what());
        }
        const int d = model->world().robot.dof();
        if (dof && d != dof)
          throw InputError(where + ": task '" + task + "' has a " + std::to_string(d) +
                           "-joint arm, the logs before it a " + std::to_string(dof) +
                           "-joint one; a body is learned on one arm");
        dof = d;
        if (!result.robot) result.robot = std::make_shared<RobotModel>(model->world().robot);
      }
      if (!line.contains("duration_s") || !line["duration_s"].is_number() ||
          !(line["duration_s"].get<double>() > 0))
        throw InputError(where + ": duration_s: expected the motions' duration (s), > 0");
      const double duration = line["duration_s"].get<double>();
      const Eigen::Vector3d base = model->world().robot.base_position;
      LabeledPair p;
      const std::optional<Choice> c = ChoiceFromString(line["choice"].get<std::string>());
      if (!c) throw InputError(where + ": choice: expected A, B or tie");
      p.choice = *c;
      for (const char* key : {"a_waypoints_rad", "b_waypoints_rad"}) {
        const Eigen::MatrixXd x = LoggedWaypoints(line[key], dof, where, key);
        (key[0] == 'a' ? p.a : p.b) = TrackedStates(Execute(*model, Trajectory{x, duration}), base);
      }
      auto it =
          std::find_if(out.begin(), out.end(), [&](const auto& s) { return s.first == style; });
      if (it == out.end()) it = out.insert(out.end(), {style, {}});
      it->second.push_back(std::move(p));
      ++pairs;
    }
    if (progress) progress(log, pairs);
  }
  for (const std::string& s : styles)
    if (std::none_of(out.begin(), out.end(), [&](const auto& o) { return o.first == s; }))
      throw InputError("--styles: no answered query of style '" + s + "' in the logs");
  return result;
}

PretrainResult PretrainFromLogs(
    const std::vector<std::string>& logs, const std::vector<std::string>& styles,
    const NeuralTrainOptions& o, const std::string& out,
    const std::function<void(const std::string& log, size_t pairs)>& progress) {
  if (!o.pretrained.empty())
    throw InputError("neural.pretrained: a body is learned from a fresh network; leave it out");
  if (out.empty()) throw InputError("out: give the body file to write (.json)");
  const LoggedPairs logged = LoggedStylePairs(logs, styles, progress);
  if (logged.styles.empty())
    throw InputError("the label logs hold no answered query with its motions");
  PretrainResult r;
  r.skipped = logged.skipped;
  r.body = PretrainNeural(logged.robot, logged.styles, o, &r.fit);
  const nlohmann::json about = {{"label_logs", logs},
                                {"seed", o.seed},
                                {"steps", o.steps},
                                {"learning_rate", o.learning_rate},
                                {"l2", o.l2},
                                {"dropout", o.dropout},
                                {"rotations", o.rotations},
                                {"loss", r.fit.loss},
                                {"seconds", r.fit.seconds}};
  WriteNeuralBody(r.body, out, about);
  return r;
}

}  // namespace stylecost
