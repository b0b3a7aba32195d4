#include "learn/trainer.h"

#include <chrono>
#include <memory>
#include <random>

#include "core/error.h"
#include "core/fnv.h"

namespace stylecost {
namespace {

double Ms(std::chrono::steady_clock::time_point t0) {
  return 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The rater's queries for a batch's pairs.
std::vector<RaterQuery> Queries(const TrainConfig& o, const BatchPlan& m, int batch,
                                int* query_id) {
  std::vector<RaterQuery> qs(m.pairs.size());
  for (size_t k = 0; k < m.pairs.size(); ++k) {
    const PoolMotion& a = m.pool[m.pairs[k].first];
    const PoolMotion& b = m.pool[m.pairs[k].second];
    RaterQuery& q = qs[k];
    q.id = ++*query_id;
    q.style = o.style;
    q.a = &a.tracked;
    q.b = &b.tracked;
    q.task = a.item->scene->task;
    q.instance = a.item->inst->name;
    q.batch = batch;
    q.model = a.item->scene->model.get();
    q.waypoints_a = &a.waypoints;
    q.waypoints_b = &b.waypoints;
  }
  return qs;
}

std::vector<TrainItem> Items(const std::vector<TrainingScene>& scenes) {
  std::vector<TrainItem> items;
  for (const TrainingScene& s : scenes)
    for (const Instance& i : s.train) items.push_back({&s, &i});
  if (items.empty())
    throw InputError("tasks: no train instances in " + std::to_string(scenes.size()) + " tasks");
  for (const TrainingScene& s : scenes)
    if (s.model->world().robot.joint_names != scenes[0].model->world().robot.joint_names)
      throw InputError("tasks: the tasks' scenes hold different arms");
  return items;
}

}  // namespace

StyleCost FitStyleCost(const TrainConfig& o, std::shared_ptr<const RobotModel> robot,
                       const std::vector<LabeledPair>& pairs, FitReport* report, uint64_t seed) {
  return o.Kind().Fit(FitInput{o, std::move(robot), pairs, seed}, report);
}

TrainResult TrainStyleCost(const TrainOptions& opts, const std::vector<TrainingScene>& scenes,
                           Rater* rater, const std::function<void(const BatchLog&)>& progress) {
  const auto t_start = std::chrono::steady_clock::now();
  const TrainConfig& o = opts.config;
  if (const std::string err = o.Validate(); !err.empty()) throw InputError(err);
  const std::vector<TrainItem> items = Items(scenes);
  const auto robot = std::make_shared<RobotModel>(scenes[0].model->world().robot);
  LabelLog log(opts.label_log);
  const AnswerSetup answers{opts.label_log, &opts.replay, o.style, o.StrategyName(), o.duration};
  std::mt19937_64 rng(o.seed);
  TrainResult out;
  std::unique_ptr<StyleCost> current;  // none before the first labels: SSD alone
  int query_id = 0;
  for (int b = 0; static_cast<int>(out.pairs.size()) < o.labels; ++b) {
    BatchLog bl;
    bl.batch = b + 1;
    const TrainItem& it = items[b % items.size()];
    bl.task = it.scene->task;
    bl.instance = it.inst->name;
    const int want = std::min(o.batch, o.labels - static_cast<int>(out.pairs.size()));
    const BatchPlan m = MakeBatch({o, items, b, current.get(), out.pairs, robot, want}, &rng, &bl);
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<RaterQuery> qs = Queries(o, m, bl.batch, &query_id);
    const std::vector<Choice> choices = AnswerQueries(answers, qs, rater, &log, &bl);
    for (size_t k = 0; k < qs.size(); ++k)
      out.pairs.push_back({TrackedStates(*qs[k].a, robot->base_position),
                           TrackedStates(*qs[k].b, robot->base_position), choices[k]});
    bl.rate_ms = Ms(t0);
    bl.labels = static_cast<int>(out.pairs.size());
    current = std::make_unique<StyleCost>(FitStyleCost(
        o, robot, out.pairs, &bl.fit, Fnv1a(o.seed, "posterior/" + std::to_string(b))));
    if (opts.evaluate) bl.heldout_accuracy = opts.evaluate(*current);
    out.batches.push_back(bl);
    if (progress) progress(bl);
  }
  out.cost = *current;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  std::vector<std::string> sources;
  for (const TrainingScene& s : scenes) sources.push_back(s.source);
  const nlohmann::json fit_info = out.cost.training;
  out.cost.training = {
      {"labels", out.pairs.size()},
      {"batch", o.batch},
      {"lambda", o.lambda},
      {"seed", o.seed},
      {"queries", o.StrategyName()},
      {"rater", rater->Describe()},
      {"tasks", sources},
      {"training_accuracy",
       out.batches.back().fit.accuracy}};  // no wall time: the same seed gives the same file
  out.cost.training.update(fit_info);
  return out;
}

}  // namespace stylecost
