// Reading and validating experiment files.
#include "learn/runner/experiment_config.h"

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>

#include "core/error.h"
#include "core/style_features.h"
#include "learn/style_cost.h"
#include "tasks/task.h"
#include "tasks/yaml_util.h"

namespace stylecost {
namespace {

namespace fs = std::filesystem;

std::string Where(const YamlReader& r, const YAML::Node& n) {
  return r.path() + ":" + std::to_string(n.Mark().line + 1);
}

bool Bool(const YamlReader& r, const YAML::Node& n, const std::string& key) {
  if (!n.IsScalar()) r.Fail(n, key, "expected true or false");
  try {
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    r.Fail(n, key, "expected true or false, got '" + n.as<std::string>() + "'");
  }
}

double Positive(const YamlReader& r, const YAML::Node& n, const std::string& key) {
  const double v = r.Number(n, key);
  if (!(v > 0)) r.Fail(n, key, "expected a positive number, got " + n.as<std::string>());
  return v;
}

double NonNegative(const YamlReader& r, const YAML::Node& n, const std::string& key) {
  const double v = r.Number(n, key);
  if (!(v >= 0)) r.Fail(n, key, "expected a number >= 0, got " + n.as<std::string>());
  return v;
}

double Probability(const YamlReader& r, const YAML::Node& n, const std::string& key) {
  const double v = r.Number(n, key);
  if (!(v >= 0 && v <= 1))
    r.Fail(n, key, "expected a number in [0, 1], got " + n.as<std::string>());
  return v;
}

int AtLeast(const YamlReader& r, const YAML::Node& n, const std::string& key, int lo) {
  const int v = r.Integer(n, key);
  if (v < lo)
    r.Fail(n, key, "expected an integer >= " + std::to_string(lo) + ", got " + n.as<std::string>());
  return v;
}

std::string OneOf(const YamlReader& r, const YAML::Node& n, const std::string& key,
                  std::initializer_list<const char*> allowed) {
  const std::string v = r.String(n, key);
  std::string list;
  for (const char* a : allowed) {
    if (v == a) return v;
    list += std::string(list.empty() ? "" : ", ") + a;
  }
  r.Fail(n, key, "expected one of " + list + ", got '" + v + "'");
}

std::vector<std::string> Strings(const YamlReader& r, const YAML::Node& n, const std::string& key) {
  if (!n.IsSequence()) r.Fail(n, key, "expected a list of strings");
  std::vector<std::string> out;
  for (size_t i = 0; i < n.size(); ++i)
    out.push_back(r.String(n[i], key + "[" + std::to_string(i) + "]"));
  return out;
}

void ReadRater(const YamlReader& r, const YAML::Node& n, const std::string& key, RaterConfig* rc,
               TraitWeights* traits, bool* has_traits) {
  r.ExpectMap(n, key, {"kind", "beta", "lapse", "tie_band", "command", "timeout_s", "traits"});
  if (r.Has(n, "kind")) {
    rc->kind = *RaterKindFromString(
        OneOf(r, n["kind"], key + ".kind", {"simulated", "external", "human"}));
    // A person on the labeling page: no timeout unless one is given.
    if (rc->kind == RaterKind::kHuman && !r.Has(n, "timeout_s")) rc->timeout_s = 0;
  }
  if (r.Has(n, "beta")) rc->beta = NonNegative(r, n["beta"], key + ".beta");
  if (r.Has(n, "lapse")) rc->lapse = Probability(r, n["lapse"], key + ".lapse");
  if (r.Has(n, "tie_band")) rc->tie_band = NonNegative(r, n["tie_band"], key + ".tie_band");
  if (r.Has(n, "command")) rc->command = r.String(n["command"], key + ".command");
  if (r.Has(n, "timeout_s")) rc->timeout_s = Positive(r, n["timeout_s"], key + ".timeout_s");
  if (r.Has(n, "traits")) {
    const YAML::Node t = n["traits"];
    if (!t.IsMap() || t.size() == 0)
      r.Fail(t, key + ".traits", "expected a mapping of trait weights (lift, pointing_up, ...)");
    TraitWeights w;
    for (const auto& kv : t) {
      const std::string k = kv.first.as<std::string>();
      const auto& names = TraitWeights::Names();
      const auto it = std::find(names.begin(), names.end(), k);
      if (it == names.end()) {
        std::string list;
        for (const auto& s : names) list += (list.empty() ? "" : ", ") + s;
        r.Fail(kv.first, key + ".traits." + k, "unknown trait (expected one of: " + list + ")");
      }
      w[it - names.begin()] = r.Number(kv.second, key + ".traits." + k);
    }
    *traits = w;
    *has_traits = true;
  }
}

}  // namespace

std::vector<std::string> ExperimentConfig::LearnedCosts() const {
  std::vector<std::string> out;
  for (const auto& c : costs)
    if (c != "ssd") out.push_back(c);
  return out;
}

ExperimentConfig LoadExperiment(const std::string& path) {
  const YamlReader r(path);
  const YAML::Node root = r.root();
  ExperimentConfig c;
  c.file = path;
  r.ExpectMap(root, "",
              {"name",       "description", "seed",  "robot",      "tasks",   "styles",  "costs",
               "batch",      "lambda",      "T",     "duration",   "planner", "queries", "neural",
               "featurized", "rater",       "video", "evaluation", "output",  "jobs"});
  c.name = r.String(r.Required(root, "", "name"), "name");
  if (!std::regex_match(c.name, std::regex("[A-Za-z0-9_.-]+")))
    r.Fail(root["name"], "name",
           "expected letters, digits, '_', '-' or '.' (it names the output directory)");
  if (r.Has(root, "seed")) {
    const int s = AtLeast(r, root["seed"], "seed", 0);
    c.seed = static_cast<uint64_t>(s);
  }
  if (r.Has(root, "robot")) c.robot = r.String(root["robot"], "robot");
  if (r.Has(root, "batch")) c.batch = AtLeast(r, root["batch"], "batch", 1);
  if (r.Has(root, "lambda")) c.lambda = NonNegative(r, root["lambda"], "lambda");
  if (r.Has(root, "T")) c.T = AtLeast(r, root["T"], "T", 3);
  if (r.Has(root, "duration")) c.duration = Positive(r, root["duration"], "duration");
  if (r.Has(root, "video")) c.video = OneOf(r, root["video"], "video", {"off", "fast", "study"});
  if (r.Has(root, "jobs")) c.jobs = AtLeast(r, root["jobs"], "jobs", 0);

  if (r.Has(root, "costs")) {
    c.costs = Strings(r, root["costs"], "costs");
    std::set<std::string> seen;
    for (size_t i = 0; i < c.costs.size(); ++i) {
      const std::string k = "costs[" + std::to_string(i) + "]";
      OneOf(r, root["costs"][i], k, {"featurized", "neural", "ssd"});
      if (!seen.insert(c.costs[i]).second) r.Fail(root["costs"][i], k, "listed twice");
    }
    if (!seen.count("ssd"))
      r.Fail(root["costs"], "costs",
             "expected the ssd baseline in the list (the studies compare against it)");
    if (c.LearnedCosts().empty())
      r.Fail(root["costs"], "costs", "expected at least one learned cost (featurized, neural)");
  }

  // Default rater for every style.
  RaterConfig default_rater;
  TraitWeights unused;
  bool unused_flag = false;
  if (r.Has(root, "rater"))
    ReadRater(r, root["rater"], "rater", &default_rater, &unused, &unused_flag);
  if (unused_flag)
    r.Fail(root["rater"]["traits"], "rater.traits",
           "traits belong to a style's own rater (styles[i].rater.traits)");

  // Styles.
  const YAML::Node styles = r.Required(root, "", "styles");
  if (!styles.IsSequence() || styles.size() == 0)
    r.Fail(styles, "styles", "expected a non-empty list of styles");
  std::set<std::string> style_names;
  for (size_t i = 0; i < styles.size(); ++i) {
    const std::string k = "styles[" + std::to_string(i) + "]";
    const YAML::Node s = styles[i];
    r.ExpectMap(s, k, {"name", "labels", "features", "rater"});
    StyleConfig sc;
    sc.where = Where(r, s);
    sc.name = r.String(r.Required(s, k, "name"), k + ".name");
    if (!std::regex_match(sc.name, std::regex("[a-z][a-z0-9_]*")))
      r.Fail(s["name"], k + ".name",
             "expected lower-case letters, digits and '_' (it names files)");
    if (!style_names.insert(sc.name).second)
      r.Fail(s["name"], k + ".name", "style '" + sc.name + "' is listed twice");
    if (r.Has(s, "labels")) {
      sc.labels = r.Integer(s["labels"], k + ".labels");
      if (sc.labels < 1)
        r.Fail(s["labels"], k + ".labels",
               "expected a positive label budget, got " + std::to_string(sc.labels));
    }
    if (r.Has(s, "features")) {
      sc.features = Strings(r, s["features"], k + ".features");
      if (sc.features.empty())
        r.Fail(s["features"], k + ".features", "expected at least one feature");
      for (size_t f = 0; f < sc.features.size(); ++f) {
        try {
          MakeFeature(sc.features[f]);
        } catch (const InputError& e) {
          r.Fail(s["features"][f], k + ".features[" + std::to_string(f) + "]", e.what());
        }
      }
    } else {
      sc.features = DefaultFeatures(sc.name);
    }
    sc.rater = default_rater;
    bool has_traits = false;
    if (r.Has(s, "rater")) {
      if (s["rater"].IsNull())
        r.Fail(s["rater"], k + ".rater",
               "style '" + sc.name + "' has no rater: expected a rater mapping");
      ReadRater(r, s["rater"], k + ".rater", &sc.rater, &sc.traits, &has_traits);
    }
    if (!has_traits) {
      if (!HasBuiltinRater(sc.name))
        r.Fail(s, k + ".rater",
               "style '" + sc.name +
                   "' has no rater: the built-in simulated raters know happy, "
                   "sad and hesitant; give rater.traits (weights of lift, pointing_up, peak_speed, "
                   "pause_fraction, speed_peaks, jerk) for a new style");
      sc.traits = BuiltinTraitWeights(sc.name);
    }
    if (sc.rater.kind == RaterKind::kExternal && sc.rater.command.empty())
      r.Fail(s, k + ".rater.command", "an external rater needs a command");
    c.styles.push_back(sc);
  }

  // Tasks and their instances.
  const YAML::Node tasks = r.Required(root, "", "tasks");
  if (!tasks.IsSequence() || tasks.size() == 0)
    r.Fail(tasks, "tasks", "expected a non-empty list of tasks");
  std::set<std::string> task_names;
  for (size_t i = 0; i < tasks.size(); ++i) {
    const std::string k = "tasks[" + std::to_string(i) + "]";
    YAML::Node t = tasks[i];
    TaskConfig tc;
    tc.where = Where(r, t);
    if (t.IsScalar()) {
      tc.task = t.as<std::string>();
    } else {
      r.ExpectMap(t, k, {"task", "train", "held_out"});
      tc.task = r.String(r.Required(t, k, "task"), k + ".task");
    }
    // Paths are relative to the experiment file.
    std::string resolved = tc.task;
    if (tc.task.find('/') != std::string::npos ||
        (tc.task.size() > 5 && tc.task.substr(tc.task.size() - 5) == ".yaml")) {
      fs::path p(tc.task);
      if (p.is_relative()) p = fs::path(path).parent_path() / p;
      resolved = p.lexically_normal().string();
    }
    Task task;
    try {
      task = LoadTask(ResolveTaskPath(resolved));
    } catch (const InputError& e) {
      r.Fail(t.IsScalar() ? t : t["task"], k + ".task", e.what());
    }
    tc.task = ResolveTaskPath(resolved);
    tc.name = task.name;
    if (!task_names.insert(tc.name).second) r.Fail(t, k, "task '" + tc.name + "' is listed twice");
    // The robot: every scene must include assets/robots/<robot>.xml.
    {
      std::ifstream in(task.scene_path);
      const std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      if (xml.find("robots/" + c.robot + ".xml") == std::string::npos)
        r.Fail(r.Has(root, "robot") ? root["robot"] : t, "robot",
               "the scene of task '" + tc.name + "' (" + task.scene_path +
                   ") does not hold robot '" + c.robot + "' (assets/robots/" + c.robot + ".xml)");
    }
    auto names_in = [&](const std::string& split) {
      std::vector<std::string> v;
      for (const auto& in : task.instances)
        if (split.empty() || in.split == split) v.push_back(in.name);
      return v;
    };
    const std::vector<std::string> all = names_in("");
    auto read_list = [&](const char* key, std::vector<std::string>* out) {
      const std::string kk = k + "." + key;
      *out = Strings(r, t[key], kk);
      std::set<std::string> seen;
      for (size_t j = 0; j < out->size(); ++j) {
        if (std::find(all.begin(), all.end(), (*out)[j]) == all.end())
          r.Fail(t[key][j], kk + "[" + std::to_string(j) + "]",
                 "task '" + tc.name + "' has no instance '" + (*out)[j] + "' (" + task.file + ")");
        if (!seen.insert((*out)[j]).second)
          r.Fail(t[key][j], kk + "[" + std::to_string(j) + "]", "listed twice");
      }
    };
    if (t.IsMap() && r.Has(t, "train")) {
      read_list("train", &tc.train);
      tc.train_given = true;
    } else {
      tc.train = names_in("train");
    }
    if (t.IsMap() && r.Has(t, "held_out")) {
      read_list("held_out", &tc.held_out);
      tc.held_out_given = true;
    } else {
      tc.held_out = names_in("held_out");
    }
    for (size_t j = 0; j < tc.held_out.size(); ++j)
      if (std::find(tc.train.begin(), tc.train.end(), tc.held_out[j]) != tc.train.end())
        r.Fail(tc.held_out_given ? t["held_out"][j] : (tc.train_given ? t["train"] : t),
               k + ".held_out[" + std::to_string(j) + "]",
               "instance '" + tc.held_out[j] +
                   "' is also a training instance; held-out instances must not be trained on");
    if (tc.train.empty())
      r.Fail(t, k + ".train", "task '" + tc.name + "' has no training instances");
    if (tc.held_out.empty())
      r.Fail(t, k + ".held_out", "task '" + tc.name + "' has no held-out instances");
    c.tasks.push_back(tc);
  }

  if (r.Has(root, "planner")) {
    const YAML::Node p = root["planner"];
    r.ExpectMap(p, "planner",
                {"max_iterations", "restarts", "tolerance", "mu_init", "margin", "max_cpu_time_s"});
    if (r.Has(p, "max_iterations"))
      c.planner.max_iterations = AtLeast(r, p["max_iterations"], "planner.max_iterations", 1);
    if (r.Has(p, "restarts")) c.planner.restarts = AtLeast(r, p["restarts"], "planner.restarts", 0);
    if (r.Has(p, "tolerance"))
      c.planner.tolerance = Positive(r, p["tolerance"], "planner.tolerance");
    if (r.Has(p, "mu_init")) c.planner.mu_init = Positive(r, p["mu_init"], "planner.mu_init");
    if (r.Has(p, "margin")) c.planner.path.margin = Positive(r, p["margin"], "planner.margin");
    if (r.Has(p, "max_cpu_time_s"))
      c.planner.max_cpu_time_s = Positive(r, p["max_cpu_time_s"], "planner.max_cpu_time_s");
  }
  if (r.Has(root, "queries")) {
    const YAML::Node q = root["queries"];
    r.ExpectMap(q, "queries", {"norm", "clearance", "max_draws"});
    if (r.Has(q, "norm")) c.queries.norm = Positive(r, q["norm"], "queries.norm");
    if (r.Has(q, "clearance"))
      c.queries.clearance = NonNegative(r, q["clearance"], "queries.clearance");
    if (r.Has(q, "max_draws"))
      c.queries.max_draws = AtLeast(r, q["max_draws"], "queries.max_draws", 1);
  }
  if (r.Has(root, "neural")) {
    const YAML::Node n = root["neural"];
    r.ExpectMap(
        n, "neural",
        {"hidden", "outputs", "dropout", "steps", "batch", "learning_rate", "l2", "rotations"});
    if (r.Has(n, "hidden")) {
      if (!n["hidden"].IsSequence() || n["hidden"].size() == 0)
        r.Fail(n["hidden"], "neural.hidden", "expected a non-empty list of layer sizes");
      c.neural.hidden.clear();
      for (size_t i = 0; i < n["hidden"].size(); ++i)
        c.neural.hidden.push_back(
            AtLeast(r, n["hidden"][i], "neural.hidden[" + std::to_string(i) + "]", 1));
    }
    if (r.Has(n, "outputs")) c.neural.outputs = AtLeast(r, n["outputs"], "neural.outputs", 1);
    if (r.Has(n, "dropout")) {
      c.neural.dropout = r.Number(n["dropout"], "neural.dropout");
      if (!(c.neural.dropout >= 0 && c.neural.dropout < 1))
        r.Fail(n["dropout"], "neural.dropout", "expected a number in [0, 1)");
    }
    if (r.Has(n, "steps")) c.neural.steps = AtLeast(r, n["steps"], "neural.steps", 1);
    if (r.Has(n, "batch")) c.neural.batch = AtLeast(r, n["batch"], "neural.batch", 1);
    if (r.Has(n, "learning_rate"))
      c.neural.learning_rate = Positive(r, n["learning_rate"], "neural.learning_rate");
    if (r.Has(n, "l2")) c.neural.l2 = NonNegative(r, n["l2"], "neural.l2");
    if (r.Has(n, "rotations"))
      c.neural.rotations = AtLeast(r, n["rotations"], "neural.rotations", 0);
  }
  if (r.Has(root, "featurized")) {
    const YAML::Node f = root["featurized"];
    r.ExpectMap(f, "featurized", {"l2"});
    if (r.Has(f, "l2")) c.featurized_l2 = NonNegative(r, f["l2"], "featurized.l2");
  }
  if (r.Has(root, "evaluation")) {
    const YAML::Node e = root["evaluation"];
    r.ExpectMap(e, "evaluation",
                {"heldout_pairs", "study1_participants", "study2_participants", "participants"});
    if (r.Has(e, "heldout_pairs"))
      c.heldout_pairs = AtLeast(r, e["heldout_pairs"], "evaluation.heldout_pairs", 0);
    if (r.Has(e, "study1_participants"))
      c.study1_participants =
          AtLeast(r, e["study1_participants"], "evaluation.study1_participants", 1);
    if (r.Has(e, "study2_participants"))
      c.study2_participants =
          AtLeast(r, e["study2_participants"], "evaluation.study2_participants", 1);
    if (r.Has(e, "participants")) {
      const YAML::Node p = e["participants"];
      r.ExpectMap(p, "evaluation.participants", {"beta", "lapse", "bias_sd"});
      if (r.Has(p, "beta")) {
        const Eigen::VectorXd b = r.Vector(p["beta"], "evaluation.participants.beta", 2);
        if (!(b[0] > 0 && b[1] >= b[0]))
          r.Fail(p["beta"], "evaluation.participants.beta",
                 "expected [min, max] with 0 < min <= max");
        c.participants.beta_min = b[0];
        c.participants.beta_max = b[1];
      }
      if (r.Has(p, "lapse"))
        c.participants.lapse = Probability(r, p["lapse"], "evaluation.participants.lapse");
      if (r.Has(p, "bias_sd"))
        c.participants.bias_sd = NonNegative(r, p["bias_sd"], "evaluation.participants.bias_sd");
    }
  }
  if (r.Has(root, "output")) {
    const YAML::Node o = root["output"];
    r.ExpectMap(o, "output", {"dir", "trajectories", "tracked", "plots", "report"});
    if (r.Has(o, "dir")) c.out = r.String(o["dir"], "output.dir");
    if (r.Has(o, "trajectories"))
      c.write_trajectories = Bool(r, o["trajectories"], "output.trajectories");
    if (r.Has(o, "tracked")) c.write_tracked = Bool(r, o["tracked"], "output.tracked");
    if (r.Has(o, "plots")) c.plots = Bool(r, o["plots"], "output.plots");
    if (r.Has(o, "report")) c.report = Bool(r, o["report"], "output.report");
  }
  if (c.out.empty()) c.out = "out/runs/" + c.name;
  return c;
}

nlohmann::json ToJson(const ExperimentConfig& c) {
  nlohmann::json j;
  j["file"] = c.file;
  j["name"] = c.name;
  j["seed"] = c.seed;
  j["robot"] = c.robot;
  for (const auto& t : c.tasks)
    j["tasks"].push_back(
        {{"task", t.name}, {"file", t.task}, {"train", t.train}, {"held_out", t.held_out}});
  for (const auto& s : c.styles) {
    nlohmann::json traits;
    for (size_t i = 0; i < TraitWeights::Names().size(); ++i)
      traits[TraitWeights::Names()[i]] = s.traits[i];
    nlohmann::json rater = {{"kind", ToString(s.rater.kind)}};
    if (s.rater.kind == RaterKind::kSimulated) {
      rater["beta"] = s.rater.beta;
      rater["lapse"] = s.rater.lapse;
      rater["tie_band"] = s.rater.tie_band;
    } else if (s.rater.kind == RaterKind::kExternal) {
      rater["command"] = s.rater.command;
      rater["timeout_s"] = s.rater.timeout_s;
    } else {
      rater["timeout_s"] = s.rater.timeout_s;  // 0: none
    }
    rater["traits"] = traits;
    j["styles"].push_back(
        {{"name", s.name}, {"labels", s.labels}, {"features", s.features}, {"rater", rater}});
  }
  j["costs"] = c.costs;
  j["batch"] = c.batch;
  j["lambda"] = c.lambda;
  j["T"] = c.T;
  j["duration"] = c.duration;
  j["planner"] = {{"max_iterations", c.planner.max_iterations},
                  {"restarts", c.planner.restarts},
                  {"tolerance", c.planner.tolerance},
                  {"mu_init", c.planner.mu_init},
                  {"margin", c.planner.path.margin},
                  {"max_cpu_time_s", c.planner.max_cpu_time_s}};
  j["queries"] = {{"norm", c.queries.norm},
                  {"clearance", c.queries.clearance},
                  {"max_draws", c.queries.max_draws}};
  j["neural"] = {{"hidden", c.neural.hidden},   {"outputs", c.neural.outputs},
                 {"dropout", c.neural.dropout}, {"steps", c.neural.steps},
                 {"batch", c.neural.batch},     {"learning_rate", c.neural.learning_rate},
                 {"l2", c.neural.l2},           {"rotations", c.neural.rotations}};
  j["featurized"] = {{"l2", c.featurized_l2}};
  j["video"] = c.video;
  j["evaluation"] = {{"heldout_pairs", c.heldout_pairs},
                     {"study1_participants", c.study1_participants},
                     {"study2_participants", c.study2_participants},
                     {"participants",
                      {{"beta", {c.participants.beta_min, c.participants.beta_max}},
                       {"lapse", c.participants.lapse},
                       {"bias_sd", c.participants.bias_sd}}}};
  j["output"] = {{"dir", c.out},
                 {"trajectories", c.write_trajectories},
                 {"tracked", c.write_tracked},
                 {"plots", c.plots},
                 {"report", c.report}};
  j["jobs"] = c.jobs;
  return j;
}

std::string Fingerprint(const ExperimentConfig& c) {
  nlohmann::json j = ToJson(c);
  j.erase("file");
  j.erase("jobs");
  j["output"].erase("dir");
  j.erase("video");
  return j.dump();
}

}  // namespace stylecost
