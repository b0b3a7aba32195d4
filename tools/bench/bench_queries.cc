// bench-queries: label efficiency of the query strategies, on the real pipeline.
//
// Featurized settings: a ground-truth LinearRater with true weights uniform on the unit sphere
// (one draw per seed) answers the learning loop's queries; after each batch the learned weights
// are compared with the truth (cosine of the planning weights, of the MAP, and the mean cosine of
// the posterior samples). Neural: the built-in simulated raters answer, and the learned cost
// orders held-out pairs (planned and executed on the held-out instances) against the rater's
// noise-free score. Every run is its own process (RunJobPool) writing runs/NAME.json.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>

#include "core/error.h"
#include "core/file_util.h"
#include "core/fnv.h"
#include "learn/kinds/featurized.h"
#include "learn/kinds/neural.h"
#include "learn/linear_rater.h"
#include "learn/raters.h"
#include "learn/runner/job_pool.h"
#include "learn/styles.h"
#include "learn/trainer.h"
#include "tasks/task.h"
#include "tools/bench/bench_learners.h"
#include "tools/bench/bench_pools.h"
#include "tools/cli/command_util.h"
#include "tools/cli/commands.h"
#include "tools/cli/report_script.h"
#include "tools/cli/subcommand.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace stylecost {
namespace {

const std::vector<std::string> kTasks{"carry", "place", "handover"};

std::vector<std::string> SettingFeatures(const std::string& s) {
  if (s == "happy_sad") return {"radius", "height", "orientation"};
  if (s == "hesitant") return {"radius", "height", "orientation", "velocity"};
  throw InputError("--settings: expected happy_sad or hesitant, got '" + s + "'");
}

struct Calibration {
  double median_difference = 0;  // median |w . dphi| over unit w and the paper's pairs
  double beta = 0;
};

// The rater's beta for a setting: beta_scale / the median true cost difference of the paper's
// queries on the train instances, over 500 random unit weight vectors.
Calibration Calibrate(const std::vector<TrainingScene>& scenes, const std::vector<std::string>& f,
                      double beta_scale, uint64_t seed) {
  std::vector<std::pair<int, int>> pairs;
  const auto states = PaperPoolStates(scenes, 4, seed, &pairs, nullptr);
  const auto robot = std::make_shared<RobotModel>(scenes[0].model->world().robot);
  const int k = FeatureDimension(f, 10);
  FeaturizedCost probe(robot, f, Eigen::VectorXd::Zero(k), 10);
  std::mt19937_64 rng(seed);
  std::vector<double> d;
  for (int r = 0; r < 500; ++r) {
    const Eigen::VectorXd w = UniformUnitVector(k, &rng);
    for (const auto& [i, j] : pairs)
      d.push_back(std::abs(w.dot(probe.Features(states[j]) - probe.Features(states[i]))));
  }
  Calibration c;
  c.median_difference = Median(d);
  c.beta = beta_scale / c.median_difference;
  return c;
}

json FeaturizedRun(const BenchQueriesArgs& a, const QueryBenchRun& run, double beta) {
  const std::vector<std::string> f = SettingFeatures(run.setting);
  const uint64_t s = Fnv1a(a.seed, run.setting + "/" + std::to_string(run.seed));
  const auto scenes = LoadTrainingScenes(kTasks, {}, PlannerOptions{});
  const auto robot = std::make_shared<RobotModel>(scenes[0].model->world().robot);
  const int k = FeatureDimension(f, 10);
  std::mt19937_64 rng(s);
  const Eigen::VectorXd truth = UniformUnitVector(k, &rng);
  LinearRater rater(std::make_shared<FeaturizedCost>(robot, f, truth, 10), robot->base_position,
                    beta, a.lapse, s ^ 0x5eedULL);
  TrainOptions o;
  TrainConfig& c = o.config;
  c = a.base;  // the shared options; then this run's
  c.style = "bench";
  c.features = f;
  c.labels = *std::max_element(a.budgets.begin(), a.budgets.end());
  c.seed = s;
  c.strategy = run.strategy;
  json last;
  o.evaluate = [&](const StyleCost& sc) {
    const FeaturizedModel& m = *AsFeaturized(sc);
    const auto& p = sc.training["posterior"];
    const Eigen::VectorXd map =
        Eigen::Map<const Eigen::VectorXd>(p["map"].get<std::vector<double>>().data(), k);
    double mean_cos = 0;
    for (int i = 0; i < m.samples().cols(); ++i)
      mean_cos += Cosine(m.samples().col(i), truth) / m.samples().cols();
    last = {{"alignment", Cosine(m.featurized().weights(), truth)},
            {"alignment_map", Cosine(map, truth)},
            {"mean_cosine", mean_cos}};
    return std::nan("");
  };
  json curve = json::array();
  const auto t0 = std::chrono::steady_clock::now();
  TrainStyleCost(o, scenes, &rater, [&](const BatchLog& b) {
    json row = last;
    row["labels"] = b.labels;
    row["select_ms"] = b.select_ms;
    row["plan_ms"] = b.plan_ms;
    row["execute_ms"] = b.execute_ms;
    row["candidates"] = b.candidates;
    curve.push_back(row);
  });
  return {{"name", run.name},
          {"setting", run.setting},
          {"strategy", run.strategy},
          {"seed", run.seed},
          {"features", f},
          {"truth", std::vector<double>(truth.data(), truth.data() + k)},
          {"beta", beta},
          {"lapse", a.lapse},
          {"answered", rater.answered()},
          {"agreed_noise_free", rater.agreed()},
          {"seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()},
          {"curve", curve}};
}

struct Spread {
  double median, p10, p90;
};
Spread SpreadOf(const std::vector<double>& v) {
  return {Median(v), Quantile(v, 0.1), Quantile(v, 0.9)};
}
json ToJson(const Spread& s) { return {{"median", s.median}, {"p10", s.p10}, {"p90", s.p90}}; }

// Value of `key` in the curve row at `labels` (the last row with at most that many labels).
double At(const json& curve, int labels, const char* key) {
  double v = std::nan("");
  for (const auto& r : curve)
    if (r["labels"].get<int>() <= labels) v = r[key].get<double>();
  return v;
}

}  // namespace

int RunBenchQueries(const BenchQueriesArgs& a) {
  const auto t_start = std::chrono::steady_clock::now();
  for (const std::string& s : a.strategies)
    if (!FindQueryStrategy(s))
      throw InputError("--strategies: expected one of " + QueryStrategyList() + ", got '" + s +
                       "'");
  for (const std::string& s : a.neural_strategies)
    if (!FindQueryStrategy(s))
      throw InputError("--neural-strategies: expected one of " + QueryStrategyList() + ", got '" +
                       s + "'");
  MakeDirectories(a.out + "/runs");
  json report = {{"benchmark", "queries"},
                 {"seed", a.seed},
                 {"seeds", a.seeds},
                 {"budgets", a.budgets},
                 {"lapse", a.lapse},
                 {"beta_scale", a.beta_scale},
                 {"candidates", a.base.queries.candidates},
                 {"instances", a.base.queries.instances},
                 {"norm_rad", a.base.queries.norm},
                 {"retime", a.base.queries.retime},
                 {"pool_norm_rad", a.base.queries.pool_norm},
                 {"prior_norm", FeaturizedOptions(a.base).posterior.prior_norm},
                 {"model_lapse", FeaturizedOptions(a.base).posterior.lapse},
                 {"neural",
                  {{"hidden", NeuralOptions(a.base).hidden},
                   {"outputs", NeuralOptions(a.base).outputs},
                   {"dropout", NeuralOptions(a.base).dropout},
                   {"steps", NeuralOptions(a.base).steps},
                   {"l2", NeuralOptions(a.base).l2},
                   {"rotations", NeuralOptions(a.base).rotations},
                   {"learning_rate", NeuralOptions(a.base).learning_rate},
                   {"ensemble", a.base.ensemble},
                   {"output_init", NeuralOptions(a.base).output_init},
                   {"output_bias", NeuralOptions(a.base).output_bias},
                   {"context", NeuralOptions(a.base).context},
                   {"differences", NeuralOptions(a.base).differences},
                   {"inputs", NeuralOptions(a.base).inputs}}},
                 {"learners", a.learners},
                 {"settings", json::object()}};
  std::map<std::string, double> beta;
  if (a.seeds > 0) {
    const auto scenes = LoadTrainingScenes(kTasks, {}, PlannerOptions{});
    for (const std::string& s : a.settings) {
      const Calibration c = Calibrate(scenes, SettingFeatures(s), a.beta_scale, a.seed);
      beta[s] = c.beta;
      report["settings"][s] = {{"features", SettingFeatures(s)},
                               {"weights", FeatureDimension(SettingFeatures(s), 10)},
                               {"median_true_difference", c.median_difference},
                               {"beta", c.beta}};
      std::printf(
          "%s: %d weights, median |true cost difference| of the paper's pairs %.4g, "
          "rater beta %.4g\n",
          s.c_str(), FeatureDimension(SettingFeatures(s), 10), c.median_difference, c.beta);
    }
  }
  std::vector<QueryBenchRun> runs;
  for (const std::string& s : a.settings)
    for (const std::string& q : a.strategies)
      for (int i = 0; i < a.seeds; ++i)
        runs.push_back({s + "-" + q + "-" + std::to_string(i), s, q, i});
  for (const std::string& s : a.neural_styles)
    if (!HasBuiltinRater(s))
      throw InputError("--neural-styles: expected built-in styles, got '" + s + "'");
  for (const std::string& l : a.learners) ParseLearner(l, "--learners");
  const std::vector<std::string> styles =
      a.neural_styles.empty() ? BuiltinStyleNames() : a.neural_styles;
  for (const std::string& learner : a.learners)
    for (const std::string& style : styles)
      for (const std::string& q : a.neural_strategies)
        for (int i = 0; i < a.neural_seeds; ++i) {
          std::string tag = learner;  // file names: neural-happy-random-0, neural_motion-...
          std::replace(tag.begin(), tag.end(), ':', '_');
          runs.push_back(
              {tag + "-" + style + "-" + q + "-" + std::to_string(i), learner + "/" + style, q, i});
        }
  if (a.neural_seeds > 0) PrepareBodies(a, styles);
  std::vector<PoolJob> jobs;
  std::vector<size_t> todo;
  for (size_t i = 0; i < runs.size(); ++i)
    if (!PathExists(a.out + "/runs/" + runs[i].name + ".json")) {
      jobs.push_back({runs[i].name, runs[i].name});
      todo.push_back(i);
    }
  std::printf("%zu runs (%zu done before), %d at once\n", runs.size(), runs.size() - todo.size(),
              a.jobs > 0 ? a.jobs : static_cast<int>(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN))));
  JobPoolOptions po;
  po.parallel = a.jobs > 0 ? a.jobs : static_cast<int>(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN)));
  po.error_file = [&](const std::string& key) { return a.out + "/runs/" + key + ".error"; };
  po.keep_going = true;  // a run that fails (its .error file says why) is counted, not fatal
  int started = 0;
  po.on_start = [&](const PoolJob& j, pid_t) {
    ++started;
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    std::printf("  [%d/%zu, %.0f s] %s\n", started, jobs.size(), s, j.label.c_str());
    std::fflush(stdout);
  };
  RunJobPool(
      jobs,
      [&](size_t i) {
        const QueryBenchRun& r = runs[todo[i]];
        const json j =
            IsLearnerSetting(r.setting) ? LearnerRun(a, r) : FeaturizedRun(a, r, beta[r.setting]);
        WriteFileAtomic(a.out + "/runs/" + r.name + ".json", j.dump(1) + "\n");
      },
      po);
  // Aggregate.
  std::map<std::pair<std::string, std::string>, std::vector<json>> by;
  std::map<std::pair<std::string, std::string>, int> failed;
  for (const QueryBenchRun& r : runs) {
    const std::string f = a.out + "/runs/" + r.name + ".json";
    if (!PathExists(f)) {
      ++failed[{r.setting, r.strategy}];
      std::printf("run %s failed: %s/runs/%s.error\n", r.name.c_str(), a.out.c_str(),
                  r.name.c_str());
      continue;
    }
    by[{r.setting, r.strategy}].push_back(ReadJsonFile(f));
  }
  json results = json::array();
  std::printf("\n%-18s %-17s %6s %22s %22s %22s %9s\n", "setting", "strategy", "labels",
              "alignment med [p10,p90]", "map med [p10,p90]", "mean_cos med [p10,p90]",
              "select_ms");
  for (const auto& [key, rs] : by) {
    const bool neural = IsLearnerSetting(key.first);
    json row = {{"setting", key.first},
                {"strategy", key.second},
                {"runs", rs.size()},
                {"failed_runs", failed[key]},
                {"budgets", json::array()}};
    std::vector<double> sel, secs, batch_ms;
    double answered = 0, agreed = 0;
    for (const json& r : rs) {
      for (const auto& c : r["curve"]) {
        sel.push_back(c["select_ms"].get<double>());
        batch_ms.push_back(c["select_ms"].get<double>() + c["plan_ms"].get<double>() +
                           c["execute_ms"].get<double>());
      }
      secs.push_back(r["seconds"].get<double>());
      answered += r.value("answered", 0);
      agreed += r.value("agreed_noise_free", 0);
    }
    row["select_ms_median"] = Median(sel);
    row["pool_ms_median"] = Median(batch_ms);  // plan + execute + select, per batch
    row["run_seconds_median"] = Median(secs);
    if (!neural) row["noise_free_agreement"] = answered > 0 ? agreed / answered : 0;
    for (int labels : neural ? a.neural_budgets : a.budgets) {
      json b = {{"labels", labels}};
      if (neural) {
        std::vector<double> acc;
        for (const json& r : rs) acc.push_back(At(r["curve"], labels, "heldout_accuracy"));
        const Spread s = SpreadOf(acc);
        b["heldout_accuracy"] = ToJson(s);
        std::printf("%-18s %-17s %6d  accuracy %.3f [%.3f, %.3f]\n", key.first.c_str(),
                    key.second.c_str(), labels, s.median, s.p10, s.p90);
      } else {
        std::string line;
        for (const char* m : {"alignment", "alignment_map", "mean_cosine"}) {
          std::vector<double> v;
          for (const json& r : rs) v.push_back(At(r["curve"], labels, m));
          const Spread s = SpreadOf(v);
          b[m] = ToJson(s);
          char buf[64];
          std::snprintf(buf, sizeof buf, "  %.3f [%.3f, %.3f]  ", s.median, s.p10, s.p90);
          line += buf;
        }
        std::printf("%-18s %-17s %6d %s %9.1f\n", key.first.c_str(), key.second.c_str(), labels,
                    line.c_str(), Median(sel));
      }
      row["budgets"].push_back(b);
    }
    if (!neural)
      std::printf(
          "%-18s %-17s noise-free agreement of the answers %.3f; per batch: select %.1f ms, "
          "plan + execute + select %.0f ms (medians)\n",
          key.first.c_str(), key.second.c_str(), row["noise_free_agreement"].get<double>(),
          Median(sel), Median(batch_ms));
    results.push_back(row);
  }
  report["results"] = results;
  report["seconds"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  const std::string path = a.out + "/bench_queries.json";
  WriteFileAtomic(path, report.dump(2) + "\n");
  std::printf("\nwrote %s (%.0f s)\n", path.c_str(), report["seconds"].get<double>());
  if (a.plots) {
    std::string out;
    const auto files = RunBenchQueriesPlots(a.out, &out);
    if (!files) {
      std::fprintf(stderr, "warning: the plots failed (tools/cli/report.py):\n%s\n", out.c_str());
    } else {
      for (const auto& f : *files) std::printf("wrote %s/%s\n", a.out.c_str(), f.c_str());
    }
  }
  return 0;
}

Subcommand AddBenchQueries(CLI::App* app) {
  auto bq = std::make_shared<BenchQueriesArgs>();
  auto* bqs = app->add_subcommand(
      "bench-queries",
      "Benchmark label efficiency: query strategies against known true weights, and the neural "
      "cost's held-out accuracy");
  bqs->add_option("--settings", bq->settings, "happy_sad (3 features), hesitant (12)")
      ->delimiter(',');
  bqs->add_option("--strategies", bq->strategies, "random, information_gain, disagreement")
      ->delimiter(',');
  bqs->add_option("--seeds", bq->seeds, "True weight vectors per setting")
      ->check(CLI::Range(0, 100000));
  bqs->add_option("--budgets", bq->budgets, "Label counts reported")
      ->delimiter(',')
      ->check(CLI::Range(1, 100000));
  bqs->add_option("--beta-scale", bq->beta_scale,
                  "Rater beta = this / median true cost difference of the paper's pairs")
      ->check(RuleCheck(Rule::Positive()));
  bqs->add_option("--lapse", bq->lapse, "Rater lapse rate")->check(CLI::Range(0.0, 1.0));
  bqs->add_option("--neural-seeds", bq->neural_seeds, "Neural runs per style (0: none)")
      ->check(CLI::Range(0, 100000));
  bqs->add_option("--neural-budgets", bq->neural_budgets, "Neural label counts reported")
      ->delimiter(',')
      ->check(CLI::Range(1, 100000));
  bqs->add_option("--neural-strategies", bq->neural_strategies, "Neural query strategies")
      ->delimiter(',');
  bqs->add_option("--learners", bq->learners,
                  "Held-out learners side by side: cost kinds, or neural:paper, neural:motion; "
                  "+pretrained: from a body of the other styles (neural:motion+pretrained)")
      ->delimiter(',');
  bqs->add_option("--pretrain-styles", bq->pretrain_styles,
                  "Learners ...+pretrained: the styles a body is pretrained on (minus the one "
                  "learned)")
      ->delimiter(',');
  bqs->add_option("--pretrain-labels", bq->pretrain_labels,
                  "Learners ...+pretrained: simulated labels per pretraining style")
      ->check(CLI::Range(8, 100000));
  bqs->add_option("--pretrain-steps", bq->pretrain_steps,
                  "Learners ...+pretrained: Adam steps of each body")
      ->check(CLI::Range(1, 1000000));
  bqs->add_option("--neural-styles", bq->neural_styles,
                  "Built-in styles the learners are held out on (default: all)")
      ->delimiter(',');
  // The training options every run shares, made from TrainConfig's fields and rules (the bounds
  // of experiment files), under the benchmark's own flag names.
  static const CliFlags::Names names{
      {{"queries.candidates", "--candidates"},
       {"queries.instances", "--instances"},
       {"queries.norm", "--norm"},
       {"queries.pool_norm", "--pool-norm"},
       {"queries.retime", "--retime"},
       {"queries.clearance", "--clearance"},
       {"queries.max_draws", "--max-draws"},
       {"featurized.prior_norm", "--prior-norm"},
       {"featurized.lapse", "--model-lapse"},
       {"featurized.samples", "--posterior-samples"},
       {"featurized.burn_in", "--posterior-burn-in"},
       {"featurized.thin", "--posterior-thin"},
       {"featurized.estimate", "--estimate"},
       {"ensemble", "--ensemble"},
       {"neural.steps", "--nn-steps"},
       {"neural.l2", "--nn-l2"},
       {"neural.learning_rate", "--nn-lr"},
       {"neural.batch", "--nn-batch"},
       {"neural.hidden", "--hidden"},
       {"neural.outputs", "--outputs"},
       {"neural.dropout", "--dropout"},
       {"neural.rotations", "--rotations"},
       {"neural.max_rotation", "--max-rotation"},
       {"neural.output_init", "--output-init"},
       {"neural.output_bias", "--output-bias"},
       {"neural.context", "--context"},
       {"neural.differences", "--differences"},
       {"neural.inputs", "--inputs"}},
      {{"queries.candidates", "Active pool: motions per batch"},
       {"queries.instances", "Active pool: instances per batch"},
       {"queries.norm", "Perturbation norm of the paper's variations (rad)"},
       {"queries.pool_norm", "Active pools: perturbation norm (rad)"},
       {"queries.retime", "Active pools: fraction of variations also retimed"},
       {"featurized.prior_norm", "Featurized prior: rms norm of the weights"},
       {"featurized.lapse", "Featurized likelihood's lapse"},
       {"ensemble", "Neural: networks per update"},
       {"neural.steps", "Neural: Adam steps per update"},
       {"neural.hidden", "Neural: hidden layer sizes"}},
      {}};
  CliFlags queries(bqs, &names, "queries");
  bq->base.queries.Visit(queries);
  CliFlags top(bqs, &names);
  bq->base.options.Visit(top);  // --prior-norm, ..., --nn-steps, ...: featurized and neural
  top("ensemble", bq->base.ensemble, Rule::Range(1, 100));
  bqs->add_option("--heldout-pairs", bq->heldout_pairs, "Neural: held-out pairs")
      ->check(CLI::Range(12, 100000));
  bqs->add_option("-j,--jobs", bq->jobs, "Processes at once (0: one per core)")
      ->check(CLI::Range(0, 1000));
  bqs->add_option("--seed", bq->seed, "Random seed");
  bqs->add_flag("!--no-plots", bq->plots, "No plots (tools/cli/report.py)");
  bqs->add_option("-o,--out", bq->out, "Output directory (runs/, bench_queries.json)");

  return {bqs, [bq] { return RunBenchQueries(*bq); }};
}

}  // namespace stylecost
