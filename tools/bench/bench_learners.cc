#include "tools/bench/bench_learners.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "core/file_util.h"
#include "core/fnv.h"
#include "learn/kinds/neural.h"
#include "learn/pretrain.h"
#include "learn/raters.h"
#include "learn/runner/job_pool.h"
#include "learn/styles.h"
#include "learn/trainer.h"
#include "tasks/task.h"
#include "tools/bench/bench_pools.h"

using nlohmann::json;

namespace stylecost {
namespace {

const std::vector<std::string> kTasks{"carry", "place", "handover"};

// OUT/bodies/INPUTS-for-STYLE-SEED.json: the body a "+pretrained" learner of `style` starts from
// in run `seed` (each run its own body, from its own draw of the other styles' answers).
std::string BodyPath(const BenchQueriesArgs& a, const std::string& inputs, const std::string& style,
                     int seed) {
  return a.out + "/bodies/" + inputs + "-for-" + style + "-" + std::to_string(seed) + ".json";
}

}  // namespace

Learner ParseLearner(const std::string& spec, const char* flag) {
  const std::string suffix = "+pretrained";
  const bool pre = spec.size() > suffix.size() &&
                   spec.compare(spec.size() - suffix.size(), suffix.size(), suffix) == 0;
  const std::string s = pre ? spec.substr(0, spec.size() - suffix.size()) : spec;
  const size_t colon = s.find(':');
  Learner l{s.substr(0, colon), colon == std::string::npos ? "" : s.substr(colon + 1), pre};
  if (pre && l.kind != "neural")
    throw InputError(std::string(flag) + ": only neural learners start from a pretrained body (" +
                     "neural+pretrained, neural:motion+pretrained), got '" + spec + "'");
  if (!FindCostKind(l.kind))
    throw InputError(std::string(flag) + ": expected a cost kind (" + CostKindList() +
                     ") or neural:paper / neural:motion, got '" + s + "'");
  if (colon != std::string::npos &&
      (l.kind != "neural" || (l.inputs != "paper" && l.inputs != "motion")))
    throw InputError(std::string(flag) +
                     ": only the neural kind takes inputs (neural:paper, neural:motion), got '" +
                     s + "'");
  return l;
}

void Learner::Apply(TrainConfig* c) const {
  c->kind = kind;
  if (!inputs.empty()) NeuralOptions(*c).inputs = inputs;
}

json LearnerRun(const BenchQueriesArgs& a, const QueryBenchRun& run) {
  const std::string style = run.setting.substr(run.setting.find('/') + 1);
  const Learner learner = ParseLearner(run.setting.substr(0, run.setting.find('/')), "--learners");
  const uint64_t s = Fnv1a(a.seed, run.setting + "/" + std::to_string(run.seed));
  // Held-out instances (the task files' held_out split, as the runner uses them), put in the
  // scenes' `train` lists for PaperPoolStates.
  std::vector<TrainingScene> held;
  for (const std::string& t : kTasks) {
    auto sc = LoadTrainingScenes({t}, {}, PlannerOptions{});
    const Task task = LoadTask(ResolveTaskPath(t));
    sc[0].train.clear();
    for (const Instance& i : ResolveInstances(task, sc[0].model->world(), kInstanceIkSeed))
      if (i.split == "held_out") sc[0].train.push_back(i);
    held.push_back(std::move(sc[0]));
  }
  std::vector<std::pair<int, int>> hp;
  std::vector<TrackedMotion> tracked;
  size_t instances = 0;
  for (const TrainingScene& sc : held) instances += sc.train.size();
  const int per = std::max<int>(1, std::ceil(a.heldout_pairs / std::max<double>(1, instances)));
  const auto hs = PaperPoolStates(held, per, a.seed ^ 0x4e1dULL, &hp, &tracked);
  std::vector<double> score;
  for (const TrackedMotion& m : tracked) score.push_back(StyleScore(style, Traits(m)));
  const auto scenes = LoadTrainingScenes(kTasks, {}, PlannerOptions{});
  SimulatedRater rater(style, 5, 0.05, s ^ 0x5eedULL);
  TrainOptions o;
  TrainConfig& c = o.config;
  c = a.base;  // the shared options; then this run's
  c.style = style;
  learner.Apply(&c);
  if (learner.pretrained)
    NeuralOptions(c).pretrained = BodyPath(a, NeuralOptions(c).inputs, style, run.seed);
  c.labels = *std::max_element(a.neural_budgets.begin(), a.neural_budgets.end());
  c.seed = s;
  c.model_seed = s ^ 0x9e37ULL;
  c.strategy = run.strategy;
  double acc = 0;
  o.evaluate = [&](const StyleCost& c) {
    int right = 0, n = 0;
    for (const auto& [i, j] : hp) {
      if (score[i] == score[j]) continue;
      ++n;
      right += (c.Score(hs[i]) < c.Score(hs[j])) == (score[i] < score[j]);
    }
    acc = n ? right / static_cast<double>(n) : 0;
    return acc;
  };
  json curve = json::array();
  const auto t0 = std::chrono::steady_clock::now();
  TrainStyleCost(o, scenes, &rater, [&](const BatchLog& b) {
    curve.push_back({{"labels", b.labels},
                     {"heldout_accuracy", acc},
                     {"training_accuracy", b.fit.accuracy},
                     {"fit_s", b.fit.seconds},
                     {"select_ms", b.select_ms},
                     {"plan_ms", b.plan_ms},
                     {"execute_ms", b.execute_ms}});
  });
  return {{"name", run.name},
          {"setting", run.setting},
          {"kind", learner.kind},
          {"inputs", learner.kind == "neural" ? NeuralOptions(c).inputs : ""},
          {"pretrained", NeuralOptions(c).pretrained},
          {"strategy", run.strategy},
          {"seed", run.seed},
          {"heldout_pairs", hp.size()},
          {"seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()},
          {"curve", curve}};
}

// Pretrains the bodies the runs need (each style's from the other pretrain styles), once.
void PrepareBodies(const BenchQueriesArgs& a, const std::vector<std::string>& styles) {
  struct Need {
    std::string inputs, style;
    int seed;
  };
  std::vector<Need> need;
  for (const std::string& spec : a.learners) {
    const Learner l = ParseLearner(spec, "--learners");
    if (!l.pretrained) continue;
    TrainConfig c = a.base;
    l.Apply(&c);
    for (const std::string& s : styles)
      for (int i = 0; i < a.neural_seeds; ++i)
        if (!PathExists(BodyPath(a, NeuralOptions(c).inputs, s, i)))
          need.push_back({NeuralOptions(c).inputs, s, i});
  }
  if (need.empty()) return;
  for (const std::string& s : a.pretrain_styles)
    if (!HasBuiltinRater(s))
      throw InputError("--pretrain-styles: expected built-in styles, got '" + s + "'");
  for (const Need& n : need)
    if (std::all_of(a.pretrain_styles.begin(), a.pretrain_styles.end(),
                    [&](const std::string& s) { return s == n.style; }))
      throw InputError("--pretrain-styles: no style other than '" + n.style + "' to pretrain on");
  std::printf("pretraining %zu bodies on %d simulated labels a style...\n", need.size(),
              a.pretrain_labels);
  std::fflush(stdout);
  const auto t0 = std::chrono::steady_clock::now();
  const LabelPool pool = TrainingLabelPool(a.pretrain_labels, a.seed ^ 0xb0d1ULL);
  const auto robot = std::make_shared<RobotModel>(
      LoadTrainingScenes({"carry"}, {}, PlannerOptions{}).front().model->world().robot);
  MakeDirectories(a.out + "/bodies");
  std::vector<PoolJob> jobs;
  for (size_t k = 0; k < need.size(); ++k)
    jobs.push_back({std::to_string(k), BodyPath(a, need[k].inputs, need[k].style, need[k].seed)});
  JobPoolOptions po;
  po.parallel = a.jobs > 0 ? a.jobs : static_cast<int>(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN)));
  po.error_file = [&](const std::string& key) { return a.out + "/bodies/" + key + ".error"; };
  RunJobPool(
      jobs,
      [&](size_t k) {
        const Need& n = need[k];
        std::vector<std::string> others;
        for (const std::string& s : a.pretrain_styles)
          if (s != n.style) others.push_back(s);
        const uint64_t seed = Fnv1a(a.seed, "body/" + std::to_string(n.seed));
        NeuralTrainOptions o = NeuralOptions(a.base);
        o.inputs = n.inputs;
        o.pretrained.clear();
        o.steps = a.pretrain_steps;
        o.seed = seed;
        FitReport r;
        const NeuralBody body =
            PretrainNeural(robot, SimulatedStyleLabels(pool, others, seed), o, &r);
        WriteNeuralBody(body, BodyPath(a, n.inputs, n.style, n.seed),
                        {{"pretrain_labels", pool.pairs.size()},
                         {"steps", o.steps},
                         {"seed", seed},
                         {"loss", r.loss},
                         {"training_accuracy", r.accuracy}});
      },
      po);
  std::printf("  %zu bodies in %s/bodies (%.0f s)\n", need.size(), a.out.c_str(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  std::fflush(stdout);
}

}  // namespace stylecost
