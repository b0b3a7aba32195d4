#include "learn/trainer.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <optional>
#include <random>

#include "core/error.h"
#include "tasks/task.h"

namespace stylecost {
namespace {

double Ms(std::chrono::steady_clock::time_point t0) {
  return 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Appends one line and syncs it to disk: an answer is committed as soon as it is given.
class LabelLog {
 public:
  explicit LabelLog(const std::string& path) : path_(path) {
    if (path.empty()) return;
    f_ = std::fopen(path.c_str(), "a");
    if (!f_) throw InputError(path + ": cannot open the label log for writing");
  }
  ~LabelLog() {
    if (f_) std::fclose(f_);
  }
  void Append(const nlohmann::json& j) {
    if (!f_) return;
    const std::string line = j.dump() + "\n";
    if (std::fwrite(line.data(), 1, line.size(), f_) != line.size() || std::fflush(f_) != 0 ||
        fsync(fileno(f_)) != 0)
      throw InputError(path_ + ": writing the label log failed");
  }

 private:
  std::string path_;
  FILE* f_ = nullptr;
};

nlohmann::json Waypoints(const Eigen::MatrixXd& x) {
  nlohmann::json out = nlohmann::json::array();
  for (int t = 0; t < x.cols(); ++t)
    out.push_back(std::vector<double>(x.col(t).data(), x.col(t).data() + x.rows()));
  return out;
}

double MaxDiff(const nlohmann::json& logged, const Eigen::MatrixXd& x) {
  if (!logged.is_array() || static_cast<int>(logged.size()) != x.cols()) return INFINITY;
  double d = 0;
  for (int t = 0; t < x.cols(); ++t) {
    const auto& col = logged[t];
    if (!col.is_array() || static_cast<int>(col.size()) != x.rows()) return INFINITY;
    for (int j = 0; j < x.rows(); ++j) {
      if (!col[j].is_number()) return INFINITY;
      d = std::max(d, std::abs(col[j].get<double>() - x(j, t)));
    }
  }
  return d;
}

Choice ParseChoice(const std::string& s, const std::string& where) {
  if (const auto c = ChoiceFromString(s)) return *c;
  throw InputError(where + ": choice: expected A, B or tie, got '" + s + "'");
}

}  // namespace

std::map<int, nlohmann::json> ReadLabelLog(const std::string& path) {
  std::map<int, nlohmann::json> out;
  std::ifstream in(path, std::ios::binary);
  if (!in) return out;
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  size_t pos = 0, good_end = 0;
  int line = 0;
  while (pos < text.size()) {
    ++line;
    const size_t nl = text.find('\n', pos);
    const bool last = nl == std::string::npos || nl + 1 == text.size();
    const std::string s = text.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos);
    nlohmann::json j = nlohmann::json::parse(s, nullptr, false);
    const bool ok = nl != std::string::npos && !j.is_discarded() && j.is_object() &&
                    j.contains("query") && j["query"].is_number_integer() && j.contains("choice") &&
                    j["choice"].is_string();
    if (!ok) {
      if (last) break;  // a crash cut the final write short: that answer was never committed
      throw InputError(path + ":" + std::to_string(line) +
                       ": expected one JSON answer object with query and choice");
    }
    out[j["query"].get<int>()] = j;
    pos = nl + 1;
    good_end = pos;
  }
  if (good_end < text.size() && truncate(path.c_str(), static_cast<off_t>(good_end)) != 0)
    throw InputError(path + ": cannot cut off the unfinished last line");
  return out;
}

std::vector<TrainingScene> LoadTrainingScenes(
    const std::vector<std::string>& tasks,
    const std::map<std::string, std::vector<std::string>>& train_instances,
    const PlannerOptions& planner, uint64_t seed, const std::string& field) {
  std::vector<TrainingScene> scenes;
  for (size_t k = 0; k < tasks.size(); ++k) {
    Task task;
    try {
      task = LoadTask(ResolveTaskPath(tasks[k]));
    } catch (const InputError& e) {
      throw InputError(field + "[" + std::to_string(k) + "]: " + e.what());
    }
    TrainingScene s;
    s.task = task.name;
    s.source = tasks[k];
    s.model = MujocoModel::Load(task.scene_path);
    s.planner = std::make_shared<Planner>(s.model->world(), planner);
    const std::vector<Instance> all = ResolveInstances(task, s.model->world(), seed);
    const auto chosen = train_instances.find(task.name);
    if (chosen == train_instances.end()) {
      for (const Instance& i : all)
        if (i.split == "train") s.train.push_back(i);
    } else {
      for (const std::string& n : chosen->second) {
        auto it =
            std::find_if(all.begin(), all.end(), [&](const Instance& i) { return i.name == n; });
        if (it == all.end())
          throw InputError(task.file + ": no instance named '" + n + "' (asked for training)");
        s.train.push_back(*it);
      }
    }
    scenes.push_back(std::move(s));
  }
  return scenes;
}

WeightedSumCost PlanningCost(const StyleCost* style, double lambda) {
  WeightedSumCost c;
  if (style) c.AddCost("style", style->cost(), 1.0);
  c.AddCost("ssd", std::make_shared<SsdCost>(), lambda);
  return c;
}

StyleCost FitStyleCost(const TrainOptions& o, std::shared_ptr<const RobotModel> robot,
                       const std::vector<LabeledPair>& pairs, FitReport* report) {
  StyleCost c;
  c.style = o.style;
  c.kind = o.kind;
  if (o.kind == CostKind::kFeaturized) {
    const std::vector<std::string> feats =
        o.features.empty() ? DefaultFeatures(o.style) : o.features;
    const int n = FeatureDimension(feats, o.T);
    FeaturizedCost probe(robot, feats, Eigen::VectorXd::Zero(n), o.T);
    std::vector<Eigen::VectorXd> pa, pb;
    std::vector<Choice> ch;
    for (const LabeledPair& p : pairs) {
      pa.push_back(probe.Features(p.a));
      pb.push_back(probe.Features(p.b));
      ch.push_back(p.choice);
    }
    const Eigen::VectorXd w = FitLinear(pa, pb, ch, o.l2, report);
    // The cost is w / ||w|| (unit norm, like the paper's w_happy and w_sad) so that lambda sets
    // the trade-off with SSD; ||w|| is the preference model's temperature, kept in the file.
    const double norm = w.norm();
    c.featurized = std::make_shared<FeaturizedCost>(robot, feats,
                                                    norm > 0 ? Eigen::VectorXd(w / norm) : w, o.T);
    c.training["bt_scale"] = norm;
  } else {
    c.neural = std::make_shared<NeuralCost>(FitNeural(robot, pairs, o.nn, report));
  }
  return c;
}

namespace {

void CheckOptions(const TrainOptions& o) {
  const TrainFields& f = o.fields;
  if (o.labels < 1) throw InputError(f.labels + ": expected a positive label budget");
  if (o.batch < 1) throw InputError(f.batch + ": expected at least one query per batch");
  if (o.T < 3) throw InputError(f.T + ": expected at least 3 waypoints");
  if (o.kind != CostKind::kFeaturized) return;
  for (size_t i = 0; i < o.features.size(); ++i) {
    try {
      MakeFeature(o.features[i]);
    } catch (const InputError& e) {
      throw InputError(f.features + "[" + std::to_string(i) + "]: " + e.what());
    }
  }
}

// A training instance of a scene; batches take them in turn.
struct Item {
  const TrainingScene* scene;
  const Instance* inst;
};

// The motions of one batch: x0, its variations, all executed.
struct BatchMotions {
  Trajectory x0;
  std::vector<Eigen::MatrixXd> vars;   // D x T, rad
  std::vector<TrackedMotion> tracked;  // 0: x0, k: vars[k - 1]
  const Eigen::MatrixXd& Waypoints(int k) const { return k == 0 ? x0.waypoints : vars[k - 1]; }
};

// x0, the optimum under the current cost (SSD alone if that fails), and `want` variations of it,
// executed in MuJoCo.
BatchMotions MakeBatchMotions(const TrainOptions& o, const Item& it, const StyleCost* current,
                              int want, std::mt19937_64* rng, BatchLog* bl) {
  const TrainingScene& sc = *it.scene;
  const Instance& inst = *it.inst;
  const std::string name = sc.task + "/" + inst.name;
  BatchMotions m;
  auto t0 = std::chrono::steady_clock::now();
  SolveResult r = sc.planner->Plan(PlanningCost(current, o.lambda), inst.start, inst.goal, o.T,
                                   o.duration, name, &m.x0);
  bl->plan_status = ToString(r.status);
  if (!r.ok()) {
    r = sc.planner->Plan(PlanningCost(nullptr, o.lambda), inst.start, inst.goal, o.T, o.duration,
                         name, &m.x0);
    bl->plan_status += " (fell back to SSD: " + std::string(ToString(r.status)) + ")";
    if (!r.ok()) throw InputError(name + ": cannot plan: " + r.message);
  }
  bl->plan_ms = Ms(t0);
  m.vars = Variations(m.x0.waypoints, want, sc.planner.get(), o.queries, rng);
  if (m.vars.empty())
    throw InputError(name + ": no collision-free variation found; lower the perturbation norm");
  t0 = std::chrono::steady_clock::now();
  m.tracked.push_back(Execute(*sc.model, m.x0));
  for (const auto& v : m.vars) m.tracked.push_back(Execute(*sc.model, Trajectory{v, o.duration}));
  bl->execute_ms = Ms(t0);
  return m;
}

// A logged answer to query q, checked against the query this setup asks now.
Choice Replayed(const TrainOptions& o, const RaterQuery& q, const nlohmann::json& e) {
  const std::string where = o.label_log + ": query " + std::to_string(q.id);
  if (e.value("style", "") != o.style || e.value("task", "") != q.task ||
      e.value("instance", "") != q.instance ||
      MaxDiff(e.value("a_waypoints_rad", nlohmann::json()), *q.waypoints_a) > 1e-9 ||
      MaxDiff(e.value("b_waypoints_rad", nlohmann::json()), *q.waypoints_b) > 1e-9)
    throw InputError(where +
                     ": the logged query differs from the one this setup asks (the "
                     "configuration or the code changed); start a fresh run");
  return ParseChoice(e.value("choice", ""), where);
}

// The batch's answers: from the label log where the query was answered before, else from the
// rater (each answer logged as it becomes final).
std::vector<Choice> Answers(const TrainOptions& o, const std::vector<RaterQuery>& qs, Rater* rater,
                            LabelLog* log, BatchLog* bl) {
  std::vector<std::optional<Choice>> choices(qs.size());
  std::vector<size_t> ask;  // indices of the queries put to the rater
  std::vector<RaterQuery> asked;
  for (size_t k = 0; k < qs.size(); ++k) {
    const auto logged = o.replay.find(qs[k].id);
    if (logged == o.replay.end()) {
      ask.push_back(k);
      asked.push_back(qs[k]);
      continue;
    }
    choices[k] = Replayed(o, qs[k], logged->second);
    ++bl->replayed;
  }
  if (!asked.empty())
    rater->AnswerBatch(asked, [&](size_t i, Choice c) {
      const RaterQuery& q = qs[ask.at(i)];
      if (choices[ask[i]]) throw std::logic_error("a rater answered a query twice");
      choices[ask[i]] = c;
      ++bl->asked;
      log->Append({{"query", q.id},
                   {"batch", q.batch},
                   {"style", o.style},
                   {"task", q.task},
                   {"instance", q.instance},
                   {"rater", rater->Describe()},
                   {"choice", ToString(c)},
                   {"duration_s", o.duration},
                   {"a_waypoints_rad", Waypoints(*q.waypoints_a)},
                   {"b_waypoints_rad", Waypoints(*q.waypoints_b)}});
    });
  std::vector<Choice> out;
  for (const auto& c : choices) {
    if (!c) throw RaterError(rater->Describe() + ": gave no answer to a query");
    out.push_back(*c);
  }
  return out;
}

}  // namespace

TrainResult TrainStyleCost(const TrainOptions& o, const std::vector<TrainingScene>& scenes,
                           Rater* rater, const std::function<void(const BatchLog&)>& progress) {
  const auto t_start = std::chrono::steady_clock::now();
  CheckOptions(o);
  std::vector<Item> items;
  std::vector<std::string> sources;
  for (const TrainingScene& s : scenes) {
    for (const Instance& i : s.train) items.push_back({&s, &i});
    sources.push_back(s.source);
  }
  if (items.empty())
    throw InputError(o.fields.tasks + ": no train instances in " + std::to_string(scenes.size()) +
                     " tasks");
  const auto robot = std::make_shared<RobotModel>(scenes[0].model->world().robot);
  for (const TrainingScene& s : scenes)
    if (s.model->world().robot.joint_names != robot->joint_names)
      throw InputError(o.fields.tasks + ": the tasks' scenes hold different arms");
  LabelLog log(o.label_log);
  std::mt19937_64 rng(o.seed);
  TrainResult out;
  std::unique_ptr<StyleCost> current;  // none before the first labels: SSD alone
  int query_id = 0;
  for (int b = 0; static_cast<int>(out.pairs.size()) < o.labels; ++b) {
    BatchLog bl;
    bl.batch = b + 1;
    const Item& it = items[b % items.size()];
    bl.task = it.scene->task;
    bl.instance = it.inst->name;
    const int want = std::min(o.batch, o.labels - static_cast<int>(out.pairs.size()));
    const BatchMotions m = MakeBatchMotions(o, it, current.get(), want, &rng, &bl);
    const auto t0 = std::chrono::steady_clock::now();
    const auto pairs = QueryPairs(static_cast<int>(m.vars.size()));
    std::vector<RaterQuery> qs(pairs.size());
    for (size_t k = 0; k < pairs.size(); ++k) {
      RaterQuery& q = qs[k];
      q.id = ++query_id;
      q.style = o.style;
      q.a = &m.tracked[pairs[k].first];
      q.b = &m.tracked[pairs[k].second];
      q.task = bl.task;
      q.instance = bl.instance;
      q.batch = bl.batch;
      q.model = it.scene->model.get();
      q.waypoints_a = &m.Waypoints(pairs[k].first);
      q.waypoints_b = &m.Waypoints(pairs[k].second);
    }
    const std::vector<Choice> choices = Answers(o, qs, rater, &log, &bl);
    for (size_t k = 0; k < pairs.size(); ++k)
      out.pairs.push_back({TrackedStates(*qs[k].a, robot->base_position),
                           TrackedStates(*qs[k].b, robot->base_position), choices[k]});
    bl.rate_ms = Ms(t0);
    bl.labels = static_cast<int>(out.pairs.size());
    current = std::make_unique<StyleCost>(FitStyleCost(o, robot, out.pairs, &bl.fit));
    if (o.evaluate) bl.heldout_accuracy = o.evaluate(*current);
    out.batches.push_back(bl);
    if (progress) progress(bl);
  }
  out.cost = *current;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  const nlohmann::json fit_info = out.cost.training;
  out.cost.training = {
      {"labels", out.pairs.size()},
      {"batch", o.batch},
      {"lambda", o.lambda},
      {"seed", o.seed},
      {"rater", rater->Describe()},
      {"tasks", sources},
      {"training_accuracy",
       out.batches.back().fit.accuracy}};  // no wall time: the same seed gives the same file
  out.cost.training.update(fit_info);
  return out;
}

}  // namespace stylecost
