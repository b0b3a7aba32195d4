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
#include "core/file_util.h"
#include "learn/fnv.h"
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
    const std::optional<nlohmann::json> parsed = TryParseJson(s, nullptr);
    const nlohmann::json j = parsed ? *parsed : nlohmann::json();
    const bool ok = nl != std::string::npos && parsed && j.is_object() && j.contains("query") &&
                    j["query"].is_number_integer() && j.contains("choice") &&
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
                       const std::vector<LabeledPair>& pairs, FitReport* report, uint64_t seed) {
  StyleCost c;
  c.style = o.style;
  c.kind = o.kind;
  if (o.kind == CostKind::kFeaturized) {
    const std::vector<std::string> feats =
        o.features.empty() ? DefaultFeatures(o.style) : o.features;
    const int n = FeatureDimension(feats, o.T);
    FeaturizedCost probe(robot, feats, Eigen::VectorXd::Zero(n), o.T);
    std::vector<Eigen::VectorXd> pa, pb, dphi;
    std::vector<Choice> ch;
    for (const LabeledPair& p : pairs) {
      pa.push_back(probe.Features(p.a));
      pb.push_back(probe.Features(p.b));
      dphi.push_back(pb.back() - pa.back());
      ch.push_back(p.choice);
    }
    const double prior = PriorSigma(o.posterior, n);
    const Eigen::VectorXd map =
        FitLinear(pa, pb, ch, 1 / (static_cast<double>(pairs.size()) * prior * prior), report);
    const LinearPosterior post = SampleLinearPosterior(dphi, ch, n, o.posterior, seed);
    // The cost is a unit vector (like the paper's w_happy and w_sad) so that lambda sets the
    // trade-off with SSD: the posterior's mean direction, or the MAP's. ||MAP|| is the
    // preference model's temperature, kept in the file.
    const double norm = map.norm();
    const Eigen::VectorXd w =
        o.map_estimate ? (norm > 0 ? Eigen::VectorXd(map / norm) : map) : post.MeanDirection();
    c.featurized = std::make_shared<FeaturizedCost>(robot, feats, w, o.T);
    c.weight_samples = post.samples;
    const auto vec = [](const Eigen::VectorXd& v) {
      return std::vector<double>(v.data(), v.data() + v.size());
    };
    c.training["bt_scale"] = norm;
    c.training["posterior"] = {{"estimate", o.map_estimate ? "map" : "mean"},
                               {"prior_norm", o.posterior.prior_norm},
                               {"lapse", o.posterior.lapse},
                               {"samples", post.samples.cols()},
                               {"acceptance", post.acceptance},
                               {"map", vec(map)},
                               {"mean_direction", vec(post.MeanDirection())},
                               {"direction_sd", vec(post.DirectionSpread())},
                               {"weight_labels", c.featurized->WeightLabels()}};
  } else {
    const int members = std::max(1, o.ensemble);
    std::mt19937_64 boot(seed);
    FitReport first;
    for (int m = 0; m < members; ++m) {
      NeuralTrainOptions nn = o.nn;
      nn.seed = o.nn.seed + 7919ULL * m;
      std::vector<LabeledPair> sample = pairs;
      if (m > 0) {  // members after the first learn from bootstrap resamples of the pairs
        std::uniform_int_distribution<size_t> pick(0, pairs.size() - 1);
        for (auto& p : sample) p = pairs[pick(boot)];
      }
      FitReport r;
      c.members.push_back(std::make_shared<NeuralCost>(FitNeural(robot, sample, nn, &r)));
      if (m == 0) first = r;
    }
    c.neural = c.members.front();
    if (report) *report = first;
    if (members > 1) c.training["ensemble"] = members;
  }
  return c;
}

Eigen::MatrixXd MemberCosts(const StyleCost& c, const std::vector<WaypointStates>& motions) {
  const int n = static_cast<int>(motions.size());
  if (c.featurized) {
    Eigen::MatrixXd phi(c.featurized->num_weights(), n);
    for (int i = 0; i < n; ++i) phi.col(i) = c.featurized->Features(motions[i]);
    if (c.weight_samples.size() == 0)  // no posterior: the cost itself is the one member
      return phi.transpose() * c.featurized->weights();
    return phi.transpose() * c.weight_samples;
  }
  std::vector<std::shared_ptr<const NeuralCost>> members = c.members;
  if (members.empty() && c.neural) members.push_back(c.neural);
  Eigen::MatrixXd out(n, members.size());
  for (size_t m = 0; m < members.size(); ++m)
    for (int i = 0; i < n; ++i)
      out(i, m) = members[m]->Value(motions[i]) / members[m]->output_scale();
  return out;
}

QueryStrategy Strategy(const TrainOptions& o) {
  return o.kind == CostKind::kNeural ? o.queries.neural_strategy : o.queries.strategy;
}

namespace {

void CheckOptions(const TrainOptions& o) {
  const TrainFields& f = o.fields;
  if (o.labels < 1) throw InputError(f.labels + ": expected a positive label budget");
  if (o.batch < 1) throw InputError(f.batch + ": expected at least one query per batch");
  if (o.T < 3) throw InputError(f.T + ": expected at least 3 waypoints");
  if (Strategy(o) != QueryStrategy::kRandom) {
    if (o.batch > 10)
      throw InputError(f.batch + ": " + ToString(Strategy(o)) +
                       " chooses at most 10 queries per batch, got " + std::to_string(o.batch));
    if (o.queries.candidates < 2 * o.queries.instances)
      throw InputError(f.candidates + ": expected at least 2 motions per instance (" +
                       std::to_string(o.queries.instances) + " instances), got " +
                       std::to_string(o.queries.candidates));
  }
  if (o.kind != CostKind::kFeaturized) {
    if (Strategy(o) != QueryStrategy::kRandom && o.ensemble < 2)
      throw InputError(f.ensemble + ": " + ToString(Strategy(o)) +
                       " queries for the neural cost need an ensemble of at least 2 networks, "
                       "got " +
                       std::to_string(o.ensemble));
    return;
  }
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

// One executed motion of a batch's pool.
struct PoolMotion {
  const Item* item;
  Eigen::MatrixXd waypoints;  // D x T, rad
  TrackedMotion tracked;
};

// Plans x0 on the item under the current cost (SSD alone if that fails), draws `want`
// variations of it and executes them all; appends x0 and then the variations to `pool`.
void AddInstanceMotions(const TrainOptions& o, const Item& it, const StyleCost* current, int want,
                        std::mt19937_64* rng, BatchLog* bl, std::vector<PoolMotion>* pool,
                        bool active = false) {
  const TrainingScene& sc = *it.scene;
  const Instance& inst = *it.inst;
  const std::string name = sc.task + "/" + inst.name;
  Trajectory x0;
  auto t0 = std::chrono::steady_clock::now();
  SolveResult r = sc.planner->Plan(PlanningCost(current, o.lambda), inst.start, inst.goal, o.T,
                                   o.duration, name, &x0);
  std::string status = ToString(r.status);
  if (!r.ok()) {
    r = sc.planner->Plan(PlanningCost(nullptr, o.lambda), inst.start, inst.goal, o.T, o.duration,
                         name, &x0);
    status += " (fell back to SSD: " + std::string(ToString(r.status)) + ")";
    if (!r.ok()) throw InputError(name + ": cannot plan: " + r.message);
  }
  bl->plan_status += (bl->plan_status.empty() ? "" : ", ") + status;
  bl->plan_ms += Ms(t0);
  const std::vector<Eigen::MatrixXd> vars =
      Variations(x0.waypoints, want, sc.planner.get(), o.queries, rng, nullptr, active);
  if (vars.empty())
    throw InputError(name + ": no collision-free variation found; lower queries." +
                     (active ? "pool_norm" : "norm") + " (the perturbation size, rad)");
  t0 = std::chrono::steady_clock::now();
  pool->push_back({&it, x0.waypoints, Execute(*sc.model, x0)});
  for (const auto& v : vars)
    pool->push_back({&it, v, Execute(*sc.model, Trajectory{v, o.duration})});
  bl->execute_ms += Ms(t0);
}

// The batch's queries: pairs of pool motions.
struct BatchPlan {
  std::vector<PoolMotion> pool;
  std::vector<std::pair<int, int>> pairs;
};

// The paper's batch: x0 of the batch's instance and its variations, paired by QueryPairs.
BatchPlan RandomBatch(const TrainOptions& o, const Item& it, const StyleCost* current, int want,
                      std::mt19937_64* rng, BatchLog* bl) {
  BatchPlan p;
  AddInstanceMotions(o, it, current, want, rng, bl, &p.pool);
  p.pairs = QueryPairs(static_cast<int>(p.pool.size()) - 1);
  return p;
}

// An active batch: a pool over `instances` items (from the batch's own), every within-instance
// pair a candidate, `want` of them chosen by joint information over the current cost's members
// (before the first labels: prior samples for the featurized cost; the paper's pairs of the
// first instance for the neural cost, which has no members yet).
// Featurized `disagreement`: a committee of MAP fits on bootstrap resamples of the labels (at
// least 8 members), in the place of the posterior samples.
StyleCost BootstrapCommittee(const TrainOptions& o, const StyleCost& current,
                             const std::vector<LabeledPair>& pairs, uint64_t seed) {
  StyleCost c = current;
  const FeaturizedCost& f = *current.featurized;
  const int members = std::max(8, o.ensemble);
  std::vector<Eigen::VectorXd> pa, pb;
  for (const LabeledPair& p : pairs) {
    pa.push_back(f.Features(p.a));
    pb.push_back(f.Features(p.b));
  }
  const double sigma = PriorSigma(o.posterior, f.num_weights());
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<size_t> pick(0, pairs.size() - 1);
  c.weight_samples.resize(f.num_weights(), members);
  for (int m = 0; m < members; ++m) {
    std::vector<Eigen::VectorXd> a, b;
    std::vector<Choice> ch;
    for (size_t i = 0; i < pairs.size(); ++i) {
      const size_t k = pick(rng);
      a.push_back(pa[k]);
      b.push_back(pb[k]);
      ch.push_back(pairs[k].choice);
    }
    c.weight_samples.col(m) = FitLinear(a, b, ch, 1 / (pairs.size() * sigma * sigma), nullptr);
  }
  return c;
}

BatchPlan ActiveBatch(const TrainOptions& o, const std::vector<Item>& items, int b,
                      const StyleCost* current, const std::vector<LabeledPair>& labelled,
                      const std::shared_ptr<const RobotModel>& robot, int want,
                      std::mt19937_64* rng, BatchLog* bl) {
  BatchPlan p;
  const int ni = std::min<int>(o.queries.instances, static_cast<int>(items.size()));
  const int per = o.queries.candidates / ni;
  std::vector<std::pair<int, int>> ranges;  // each instance's [begin, end) in the pool
  for (int k = 0; k < ni; ++k) {
    const int begin = static_cast<int>(p.pool.size());
    AddInstanceMotions(o, items[(b + k) % items.size()], current, per - 1, rng, bl, &p.pool, true);
    ranges.push_back({begin, static_cast<int>(p.pool.size())});
  }
  bl->candidates = static_cast<int>(p.pool.size());
  const auto t0 = std::chrono::steady_clock::now();
  StyleCost prior, committee;
  const StyleCost* members = current;
  if (current && current->featurized && Strategy(o) == QueryStrategy::kDisagreement) {
    committee =
        BootstrapCommittee(o, *current, labelled, Fnv1a(o.seed, "committee/" + std::to_string(b)));
    members = &committee;
  }
  if (!current && o.kind == CostKind::kFeaturized) {
    const std::vector<std::string> feats =
        o.features.empty() ? DefaultFeatures(o.style) : o.features;
    const int k = FeatureDimension(feats, o.T);
    prior.featurized =
        std::make_shared<FeaturizedCost>(robot, feats, Eigen::VectorXd::Zero(k), o.T);
    prior.weight_samples =
        SampleLinearPosterior({}, {}, k, o.posterior, Fnv1a(o.seed, "prior")).samples;
    members = &prior;
  }
  if (!members) {  // neural, no labels yet
    for (const auto& [a, bb] : QueryPairs(ranges[0].second - ranges[0].first - 1))
      if (static_cast<int>(p.pairs.size()) < want) p.pairs.push_back({a, bb});
    bl->select_ms = Ms(t0);
    return p;
  }
  std::vector<WaypointStates> states;
  for (const PoolMotion& m : p.pool)
    states.push_back(TrackedStates(m.tracked, robot->base_position));
  const Eigen::MatrixXd C = MemberCosts(*members, states);
  std::vector<std::pair<int, int>> cand;
  for (const auto& [begin, end] : ranges)
    for (int i = begin; i < end; ++i)
      for (int j = i + 1; j < end; ++j) cand.push_back({i, j});
  Eigen::MatrixXd P(cand.size(), C.cols());
  // The featurized likelihood's lapse: what an answer tells about the members.
  const double lapse = o.kind == CostKind::kFeaturized ? o.posterior.lapse : 0;
  for (size_t r = 0; r < cand.size(); ++r)
    for (int s = 0; s < C.cols(); ++s) {
      const double u = C(cand[r].second, s) - C(cand[r].first, s);
      const double p = u >= 0 ? 1 / (1 + std::exp(-u)) : std::exp(u) / (1 + std::exp(u));
      P(r, s) = lapse / 2 + (1 - lapse) * p;
    }
  std::vector<double> gains;
  for (int r : GreedyInformationBatch(P, want, &gains)) p.pairs.push_back(cand[r]);
  double info = 0;
  for (double g : gains) info += g;
  bl->information = info;
  bl->select_ms = Ms(t0);
  return p;
}

// A logged answer to query q, checked against the query this setup asks now.
Choice Replayed(const TrainOptions& o, const RaterQuery& q, const nlohmann::json& e) {
  const std::string where = o.label_log + ": query " + std::to_string(q.id);
  const std::string strategy = e.value("strategy", "random");
  if (strategy != ToString(Strategy(o)))
    throw InputError(where + ": the log's queries were chosen by '" + strategy +
                     "', this setup chooses by '" + ToString(Strategy(o)) +
                     "'; start a fresh run (strategies are not mixed)");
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
      nlohmann::json line = {{"query", q.id},
                             {"batch", q.batch},
                             {"style", o.style},
                             {"task", q.task},
                             {"instance", q.instance},
                             {"rater", rater->Describe()},
                             {"choice", ToString(c)},
                             {"duration_s", o.duration},
                             {"a_waypoints_rad", Waypoints(*q.waypoints_a)},
                             {"b_waypoints_rad", Waypoints(*q.waypoints_b)}};
      if (Strategy(o) != QueryStrategy::kRandom) line["strategy"] = ToString(Strategy(o));
      log->Append(line);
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
    const BatchPlan m =
        Strategy(o) == QueryStrategy::kRandom
            ? RandomBatch(o, it, current.get(), want, &rng, &bl)
            : ActiveBatch(o, items, b, current.get(), out.pairs, robot, want, &rng, &bl);
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<RaterQuery> qs(m.pairs.size());
    for (size_t k = 0; k < m.pairs.size(); ++k) {
      const PoolMotion& a = m.pool[m.pairs[k].first];
      const PoolMotion& bm = m.pool[m.pairs[k].second];
      RaterQuery& q = qs[k];
      q.id = ++query_id;
      q.style = o.style;
      q.a = &a.tracked;
      q.b = &bm.tracked;
      q.task = a.item->scene->task;
      q.instance = a.item->inst->name;
      q.batch = bl.batch;
      q.model = a.item->scene->model.get();
      q.waypoints_a = &a.waypoints;
      q.waypoints_b = &bm.waypoints;
    }
    const std::vector<Choice> choices = Answers(o, qs, rater, &log, &bl);
    for (size_t k = 0; k < qs.size(); ++k)
      out.pairs.push_back({TrackedStates(*qs[k].a, robot->base_position),
                           TrackedStates(*qs[k].b, robot->base_position), choices[k]});
    bl.rate_ms = Ms(t0);
    bl.labels = static_cast<int>(out.pairs.size());
    current = std::make_unique<StyleCost>(FitStyleCost(
        o, robot, out.pairs, &bl.fit, Fnv1a(o.seed, "posterior/" + std::to_string(b))));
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
      {"queries", ToString(Strategy(o))},
      {"rater", rater->Describe()},
      {"tasks", sources},
      {"training_accuracy",
       out.batches.back().fit.accuracy}};  // no wall time: the same seed gives the same file
  out.cost.training.update(fit_info);
  return out;
}

}  // namespace stylecost
