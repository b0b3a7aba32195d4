// Reading, checking and writing experiment files: ExperimentConfig's Visit below lists the
// file's keys once; YamlIn reads them (strict), JsonOut writes them (the manifest).
#include "learn/runner/experiment_config.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include "core/error.h"
#include "core/file_util.h"
#include "core/fnv.h"
#include "core/names.h"
#include "core/style_features.h"
#include "core/trajectory.h"
#include "learn/kinds/neural.h"
#include "learn/pretrain.h"
#include "learn/runner/config_io.h"
#include "learn/runner/online_config.h"
#include "learn/style_cost.h"
#include "learn/styles.h"
#include "tasks/robot_file.h"
#include "tasks/task.h"

namespace stylecost {

const char* ToString(VideoMode m) {
  switch (m) {
    case VideoMode::kOff:
      return "off";
    case VideoMode::kFast:
      return "fast";
    case VideoMode::kStudy:
      return "study";
  }
  return "?";
}

std::optional<VideoMode> VideoModeFromString(const std::string& s) {
  for (VideoMode m : EnumValues(VideoMode{}))
    if (s == ToString(m)) return m;
  return std::nullopt;
}

template <class V>
void ParticipantConfig::Visit(V& v) {
  v.Custom(
      "beta",
      [this](const YamlReader& r, const YAML::Node& n, const std::string& key) {
        const Eigen::VectorXd b = r.Vector(n, key, 2);
        if (!(b[0] > 0 && b[1] >= b[0])) r.Fail(n, key, "expected [min, max] with 0 < min <= max");
        beta_min = b[0];
        beta_max = b[1];
      },
      [this] {
        return nlohmann::json{beta_min, beta_max};
      });
  v("lapse", lapse, Rule::Probability());
  v("bias_sd", bias_sd, Rule::NonNegative());
  v("random_fraction", random_fraction, Rule::Probability());
  v("check_fail_fraction", check_fail_fraction, Rule::Probability());
}

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::vector<std::string> Strings(const YamlReader& r, const YAML::Node& n, const std::string& key) {
  if (!n.IsSequence()) r.Fail(n, key, "expected a list of strings");
  std::vector<std::string> out;
  for (size_t i = 0; i < n.size(); ++i)
    out.push_back(r.String(n[i], key + "[" + std::to_string(i) + "]"));
  return out;
}

TraitWeights ReadTraits(const YamlReader& r, const YAML::Node& t, const std::string& key) {
  if (!t.IsMap() || t.size() == 0)
    r.Fail(t, key, "expected a mapping of trait weights (lift, pointing_up, ...)");
  TraitWeights w;
  const auto& names = TraitWeights::Names();
  for (const auto& kv : t) {
    const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : "?";
    const auto it = std::find(names.begin(), names.end(), k);
    if (it == names.end()) {
      std::string list;
      for (const auto& s : names) list += (list.empty() ? "" : ", ") + s;
      r.Fail(kv.first, key + "." + k, "unknown trait (expected one of: " + list + ")");
    }
    w[it - names.begin()] = r.Number(kv.second, key + "." + k);
  }
  return w;
}

json TraitsJson(const TraitWeights& w) {
  json j;
  for (size_t i = 0; i < TraitWeights::Names().size(); ++i) j[TraitWeights::Names()[i]] = w[i];
  return j;
}

// A style's rater: the experiment's rater, overridden key by key, plus the traits.
void ReadStyleRater(const YamlReader& r, const YAML::Node& n, const std::string& key,
                    StyleConfig* sc, bool* has_traits) {
  if (n.IsNull()) r.Fail(n, key, "style '" + sc->name + "' has no rater: expected a rater mapping");
  YamlIn in(r, n, key);
  sc->rater.Visit(in);
  // A person on the labeling page: no timeout unless one is given.
  if (in.Has("kind") && sc->rater.kind == RaterKind::kHuman && !in.Has("timeout_s"))
    sc->rater.timeout_s = 0;
  in.Custom("traits", [&](const YamlReader& rr, const YAML::Node& t, const std::string& k) {
    sc->traits = ReadTraits(rr, t, k);
    *has_traits = true;
  });
  in.Finish();
}

StyleConfig ReadStyle(const YamlReader& r, const YAML::Node& s, const std::string& k,
                      const RaterConfig& default_rater) {
  StyleConfig sc;
  sc.where = r.path() + ":" + std::to_string(s.Mark().line + 1);
  sc.rater = default_rater;
  YamlIn in(r, s, k);
  in.Require("name");
  in("name", sc.name);
  if (const std::string e = NameError(sc.name, NameKind::kIdentifier); !e.empty())
    in.Fail("name", e);
  in("labels", sc.labels, TrainConfig::LabelsRule());
  sc.features = DefaultFeatures(sc.name);
  in.Custom("features", [&](const YamlReader& rr, const YAML::Node& f, const std::string& key) {
    sc.features = Strings(rr, f, key);
    if (sc.features.empty()) rr.Fail(f, key, "expected at least one feature");
    for (size_t i = 0; i < sc.features.size(); ++i) {
      try {
        MakeFeature(sc.features[i]);
      } catch (const InputError& e) {
        rr.Fail(f[i], key + "[" + std::to_string(i) + "]", e.what());
      }
    }
  });
  bool has_traits = false;
  in.Custom("rater", [&](const YamlReader& rr, const YAML::Node& n, const std::string& key) {
    ReadStyleRater(rr, n, key, &sc, &has_traits);
  });
  in.Finish();
  if (!has_traits && HasBuiltinRater(sc.name)) {
    sc.traits = BuiltinTraitWeights(sc.name);
  } else if (!has_traits && sc.rater.kind == RaterKind::kSimulated) {
    r.Fail(s, k + ".rater",
           "style '" + sc.name +
               "' has no rater: the built-in simulated raters know happy, "
               "sad and hesitant; give rater.traits (weights of lift, pointing_up, peak_speed, "
               "pause_fraction, speed_peaks, jerk) for a new style, or let people or a program "
               "label it (rater.kind human or external: no simulated studies then)");
  } else if (!has_traits) {
    sc.has_traits = false;  // people or a program judge it; the simulated studies are off
  }
  if (sc.rater.kind == RaterKind::kExternal && sc.rater.command.empty())
    r.Fail(s, k + ".rater.command", "an external rater needs a command");
  if (sc.rater.kind == RaterKind::kExternal && !(sc.rater.timeout_s > 0))
    r.Fail(s, k + ".rater.timeout_s", "an external rater needs a positive timeout (s)");
  return sc;
}

// Instance names listed under key (known to the task, none twice).
std::vector<std::string> ReadInstances(const YamlReader& r, const YAML::Node& list,
                                       const std::string& key, const Task& task) {
  const std::vector<std::string> out = Strings(r, list, key);
  std::set<std::string> seen;
  for (size_t j = 0; j < out.size(); ++j) {
    const bool known = std::any_of(task.instances.begin(), task.instances.end(),
                                   [&](const InstanceSpec& i) { return i.name == out[j]; });
    const std::string kj = key + "[" + std::to_string(j) + "]";
    if (!known)
      r.Fail(list[j], kj,
             "task '" + task.name + "' has no instance '" + out[j] + "' (" + task.file + ")");
    if (!seen.insert(out[j]).second) r.Fail(list[j], kj, "listed twice");
  }
  return out;
}

std::vector<std::string> Split(const Task& task, const std::string& split) {
  std::vector<std::string> v;
  for (const auto& in : task.instances)
    if (in.split == split) v.push_back(in.name);
  return v;
}

// The task file: paths are relative to the experiment file; every scene must hold the robot.
Task ReadTaskFile(const YamlReader& r, const YAML::Node& at, const std::string& k,
                  const std::string& robot, const YAML::Node& robot_node, TaskConfig* tc) {
  std::string resolved = tc->task;
  if (tc->task.find('/') != std::string::npos ||
      (tc->task.size() > 5 && tc->task.substr(tc->task.size() - 5) == ".yaml")) {
    fs::path p(tc->task);
    if (p.is_relative()) p = fs::path(r.path()).parent_path() / p;
    resolved = p.lexically_normal().string();
  }
  Task task;
  try {
    task = LoadTask(ResolveTaskPath(resolved));
  } catch (const InputError& e) {
    r.Fail(at, k + ".task", e.what());
  }
  tc->task = ResolveTaskPath(resolved);
  tc->name = task.name;
  // The robot must be a robot file and the scene must take it (or hold its own arm, when the
  // robot is the default).
  try {
    if (SceneTakesRobot(task.scene_path)) {
      ReadRobotFile(ResolveRobotPath(robot, r.path()));
    } else if (fs::path(robot).stem() != kDefaultRobot) {
      throw InputError("the scene of task '" + tc->name + "' (" + task.scene_path +
                       ") holds its own arm (it has no robot_mount body): robot '" + robot +
                       "' cannot be placed in it");
    }
  } catch (const InputError& e) {
    r.Fail(robot_node.IsDefined() ? robot_node : at, "robot", e.what());
  }
  return task;
}

TaskConfig ReadTask(const YamlReader& r, const YAML::Node& t, const std::string& k,
                    const std::string& robot, const YAML::Node& robot_node) {
  TaskConfig tc;
  tc.where = r.path() + ":" + std::to_string(t.Mark().line + 1);
  if (t.IsScalar()) {
    tc.task = t.as<std::string>();
    const Task task = ReadTaskFile(r, t, k, robot, robot_node, &tc);
    tc.train = Split(task, "train");
    tc.held_out = Split(task, "held_out");
  } else {
    YamlIn in(r, t, k);
    in.Require("task");
    in("task", tc.task);
    const Task task = ReadTaskFile(r, t["task"], k, robot, robot_node, &tc);
    tc.train = Split(task, "train");
    tc.held_out = Split(task, "held_out");
    in.Custom("train", [&](const YamlReader& rr, const YAML::Node& n, const std::string& key) {
      tc.train = ReadInstances(rr, n, key, task);
      tc.train_given = true;
    });
    in.Custom("held_out", [&](const YamlReader& rr, const YAML::Node& n, const std::string& key) {
      tc.held_out = ReadInstances(rr, n, key, task);
      tc.held_out_given = true;
    });
    in.Finish();
  }
  for (size_t j = 0; j < tc.held_out.size(); ++j)
    if (std::find(tc.train.begin(), tc.train.end(), tc.held_out[j]) != tc.train.end())
      r.Fail(tc.held_out_given ? t["held_out"][j] : (tc.train_given ? t["train"] : t),
             k + ".held_out[" + std::to_string(j) + "]",
             "instance '" + tc.held_out[j] +
                 "' is also a training instance; held-out instances must not be trained on");
  if (tc.train.empty()) r.Fail(t, k + ".train", "task '" + tc.name + "' has no training instances");
  if (tc.held_out.empty())
    r.Fail(t, k + ".held_out", "task '" + tc.name + "' has no held-out instances");
  return tc;
}

void ReadCosts(const YamlReader& r, const YAML::Node& n, const std::string& key,
               ExperimentConfig* c) {
  c->costs = Strings(r, n, key);
  std::set<std::string> seen;
  for (size_t i = 0; i < c->costs.size(); ++i) {
    const std::string k = key + "[" + std::to_string(i) + "]";
    const LearnedCostKind* kind = FindCostKind(c->costs[i]);
    if (c->costs[i] != "ssd" && (!kind || kind->name() != c->costs[i]))
      r.Fail(n[i], k, "expected one of " + CostKindList() + ", ssd, got '" + c->costs[i] + "'");
    if (!seen.insert(c->costs[i]).second) r.Fail(n[i], k, "listed twice");
  }
  if (!seen.count("ssd"))
    r.Fail(n, key, "expected the ssd baseline in the list (the studies compare against it)");
  if (c->LearnedCosts().empty())
    r.Fail(n, key, "expected at least one learned cost (" + CostKindList() + ")");
}

std::vector<StyleConfig> ReadStyles(const YamlReader& r, const YAML::Node& n,
                                    const std::string& key, const RaterConfig& rater) {
  if (!n.IsSequence() || n.size() == 0) r.Fail(n, key, "expected a non-empty list of styles");
  std::vector<StyleConfig> out;
  std::set<std::string> names;
  for (size_t i = 0; i < n.size(); ++i) {
    const std::string k = key + "[" + std::to_string(i) + "]";
    out.push_back(ReadStyle(r, n[i], k, rater));
    if (!names.insert(out.back().name).second)
      r.Fail(n[i]["name"], k + ".name", "style '" + out.back().name + "' is listed twice");
  }
  return out;
}

json StylesJson(const std::vector<StyleConfig>& styles) {
  json j = json::array();
  for (const auto& s : styles) {
    json rater = WriteJson(s.rater);
    if (s.has_traits) rater["traits"] = TraitsJson(s.traits);
    j.push_back(
        {{"name", s.name}, {"labels", s.labels}, {"features", s.features}, {"rater", rater}});
  }
  return j;
}

std::vector<TaskConfig> ReadTasks(const YamlReader& r, const YAML::Node& n, const std::string& key,
                                  const std::string& robot, const YAML::Node& robot_node) {
  if (!n.IsSequence() || n.size() == 0) r.Fail(n, key, "expected a non-empty list of tasks");
  std::vector<TaskConfig> out;
  std::set<std::string> names;
  for (size_t i = 0; i < n.size(); ++i) {
    const std::string k = key + "[" + std::to_string(i) + "]";
    out.push_back(ReadTask(r, n[i], k, robot, robot_node));
    if (!names.insert(out.back().name).second)
      r.Fail(n[i], k, "task '" + out.back().name + "' is listed twice");
  }
  return out;
}

json TasksJson(const std::vector<TaskConfig>& tasks) {
  json j = json::array();
  for (const auto& t : tasks)
    j.push_back({{"task", t.task}, {"train", t.train}, {"held_out", t.held_out}});
  return j;
}

// The file's queries: section: QueryOptions and each cost kind's strategy.
struct ExperimentQueries {
  QueryOptions& queries;
  std::map<std::string, std::string>& strategies;
  template <class V>
  void Visit(V& v) {
    for (const LearnedCostKind* k : CostKinds()) {
      auto& s = strategies[k->name()];
      if (s.empty()) s = k->default_strategy();
      v.OneOf(k->strategy_key().c_str(), s, QueryStrategyNames());
    }
    queries.Visit(v);
  }
};

// Every key of an experiment file, once. Order matters for reading: the robot and the
// experiment's rater before the tasks and styles that use them.
template <class V>
void Visit(V& v, ExperimentConfig& c, YAML::Node robot_node) {
  v.Require("name");
  v("name", c.name);
  v.Custom("description", [](const YamlReader&, const YAML::Node&, const std::string&) {});
  v("seed", c.seed);
  v("robot", c.robot);
  c.train.VisitShared(v);
  v("video", c.video);
  v("jobs", c.jobs, Rule::AtLeast(0));
  v.Custom(
      "costs",
      [&](const YamlReader& r, const YAML::Node& n, const std::string& k) {
        ReadCosts(r, n, k, &c);
      },
      [&] { return json(c.costs); });
  v.Map("planner", c.planner);
  ExperimentQueries queries{c.train.queries, c.strategies};
  v.Map("queries", queries);
  v.Map("evaluation", c.evaluation);
  v.Map("output", c.output);
  v.Custom(
      "rater",
      [&](const YamlReader& r, const YAML::Node& n, const std::string& k) {
        YamlIn in(r, n, k);
        c.rater.Visit(in);
        if (in.Has("kind") && c.rater.kind == RaterKind::kHuman && !in.Has("timeout_s"))
          c.rater.timeout_s = 0;
        in.Custom("traits", [](const YamlReader& rr, const YAML::Node& t, const std::string&) {
          rr.Fail(t, "rater.traits",
                  "traits belong to a style's own rater (styles[i].rater.traits)");
        });
        in.Finish();
      },
      [&] { return WriteJson(c.rater); });
  v.Require("styles");
  v.Custom(
      "styles",
      [&](const YamlReader& r, const YAML::Node& n, const std::string& key) {
        c.styles = ReadStyles(r, n, key, c.rater);
      },
      [&] { return StylesJson(c.styles); });
  v.Require("tasks");
  v.Custom(
      "tasks",
      [&](const YamlReader& r, const YAML::Node& n, const std::string& key) {
        c.tasks = ReadTasks(r, n, key, c.robot, robot_node);
      },
      [&] { return TasksJson(c.tasks); });
  // After the styles and costs its catch trials name.
  v.Custom(
      "online",
      [&](const YamlReader& r, const YAML::Node& n, const std::string& key) {
        std::vector<std::string> styles;
        for (const auto& s : c.styles) styles.push_back(s.name);
        c.online = ReadOnlineStudy(r, n, key, styles, c.LearnedCosts());
      },
      [&] { return OnlineStudyJson(c.online); });
}

// PlannerOptions::Validate's cross-field checks, at the line of the field it names.
void ValidatePlanner(const YamlReader& r, const YAML::Node& root, const PlannerOptions& p) {
  const std::string err = p.Validate();
  if (err.empty()) return;
  const std::string key = err.substr(0, err.find(':'));
  YAML::Node at = root["planner"];
  size_t start = 0;
  for (size_t dot; at.IsMap(); start = dot + 1) {
    dot = key.find('.', start);
    const YAML::Node next = at[key.substr(start, dot - start)];
    if (!next.IsDefined()) break;
    at = next;
    if (dot == std::string::npos) break;
  }
  r.Fail(at.IsDefined() ? at : root, "planner." + key, err.substr(err.find(':') + 2));
}

// neural.pretrained: relative to the experiment file; the body must load and read the network's
// inputs and context.
void CheckPretrainedBody(const YamlReader& r, TrainConfig* t) {
  NeuralTrainOptions& n = NeuralOptions(*t);
  if (n.pretrained.empty()) return;
  YAML::Node at = r.root()["neural"];
  if (at.IsMap() && at["pretrained"].IsDefined()) at = at["pretrained"];
  fs::path p(n.pretrained);
  if (p.is_relative()) p = fs::path(r.path()).parent_path() / p;
  n.pretrained = p.lexically_normal().string();
  NeuralBody body;
  try {
    body = ReadNeuralBody(n.pretrained);
  } catch (const InputError& e) {
    r.Fail(at, "neural.pretrained", e.what());
  }
  if (const std::string e = BodyMismatch(body, n); !e.empty())
    r.Fail(at, "neural.pretrained", n.pretrained + ": " + e);
}

}  // namespace

std::string ExperimentConfig::StrategyOf(const std::string& kind) const {
  const auto it = strategies.find(kind);
  if (it != strategies.end() && !it->second.empty()) return it->second;
  return FindCostKind(kind)->default_strategy();
}

TrainConfig TrainConfigFor(const ExperimentConfig& c, size_t style, const std::string& kind) {
  const StyleConfig& s = c.styles.at(style);
  const std::string key = s.name + "_" + kind;  // the job's files: labels/KEY.jsonl, ...
  TrainConfig t = c.train;
  t.style = s.name;
  t.kind = kind;
  t.labels = s.labels;
  t.features = s.features;
  t.strategy = c.StrategyOf(kind);
  t.seed = Fnv1a(c.seed, "queries/" + key);
  t.model_seed = Fnv1a(c.seed, "nn/" + key);
  return t;
}

std::string ExperimentConfig::SimulatedStudiesOff() const {
  std::string off;
  for (const auto& s : styles)
    if (!s.has_traits) off += (off.empty() ? "" : ", ") + s.name;
  if (off.empty()) return "";
  return "the simulated studies and held-out accuracies are off: no simulated-rater traits for " +
         off +
         " (people or an external program label it); stylecost study RUN_DIR serves the "
         "human studies";
}

std::vector<std::string> ExperimentConfig::LearnedCosts() const {
  std::vector<std::string> out;
  for (const auto& c : costs)
    if (c != "ssd") out.push_back(c);
  return out;
}

ExperimentConfig LoadExperiment(const std::string& path) {
  return LoadExperiment(YamlReader(path));
}

ExperimentConfig LoadExperiment(const YamlReader& r) {
  ExperimentConfig c;
  c.file = r.path();
  YamlIn in(r, r.root(), "");
  Visit(in, c, r.root()["robot"]);
  in.Finish();
  if (const std::string e = NameError(c.name, NameKind::kDirectory); !e.empty()) in.Fail("name", e);
  ValidatePlanner(r, r.root(), c.planner);
  CheckPretrainedBody(r, &c.train);
  // What each job's kind and strategy need (an ensemble for active neural queries, pools of
  // at least 2 motions per instance, at most 10 queries per active batch).
  for (const std::string& kind : c.LearnedCosts()) {
    const std::string err = TrainConfigFor(c, 0, kind).Validate();
    if (err.empty()) continue;
    const std::string key = err.substr(0, err.find(':'));
    const std::string what = err.substr(err.find(':') + 2);
    if (key == "ensemble" || key == "batch")
      in.Fail(key.c_str(), what + " (queries." + FindCostKind(kind)->strategy_key() + ": " +
                               c.StrategyOf(kind) + ")");
    if (key.rfind("queries.", 0) == 0) in.Fail("queries", key.substr(8) + ": " + what);
    in.Fail("costs", kind + ": " + err);
  }
  if (c.output.dir.empty()) c.output.dir = "out/runs/" + c.name;
  return c;
}

json ToJson(const ExperimentConfig& config) {
  ExperimentConfig c = config;
  JsonOut out;
  Visit(out, c, YAML::Node());
  return out.json();
}

std::string PretrainedBodyHash(const ExperimentConfig& c) {
  const std::string& body = NeuralOptions(c.train).pretrained;
  if (body.empty() || !PathExists(body)) return "";
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx",
                static_cast<unsigned long long>(Fnv1a(0, ReadFile(body))));
  return hex;
}

std::string Fingerprint(const ExperimentConfig& c) {
  json j = ToJson(c);
  j.erase("jobs");
  j["output"].erase("dir");
  j.erase("video");
  j.erase("online");  // how people see the results, not what they are
  // A resumed run whose body file changed is another run.
  if (const std::string h = PretrainedBodyHash(c); !h.empty()) j["neural_body_fnv1a"] = h;
  // And so is one whose robot file or model changed.
  try {
    j["robot_fnv1a"] = RobotHash(ReadRobotFile(ResolveRobotPath(c.robot, c.file)));
  } catch (const InputError&) {
  }
  return j.dump();
}

}  // namespace stylecost
