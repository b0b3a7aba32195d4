#include "learn/runner/learning_jobs.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <set>

#include "core/file_util.h"
#include "core/fnv.h"
#include "learn/people/label_db.h"
#include "learn/people/rater_factory.h"
#include "learn/runner/job_pool.h"
#include "learn/runner/server_process.h"

namespace stylecost {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct Job {
  size_t style;  // index into c.styles
  std::string cost;
  std::string key;  // "sad_featurized"
};

json BatchRow(const BatchLog& b) {
  return {{"batch", b.batch},
          {"labels", b.labels},
          {"task", b.task},
          {"instance", b.instance},
          {"plan_status", b.plan_status},
          {"heldout_accuracy",
           std::isnan(b.heldout_accuracy) ? json(nullptr) : json(b.heldout_accuracy)},
          {"training_accuracy", b.fit.accuracy},
          {"training_loss", b.fit.loss},
          {"candidates", b.candidates},
          {"information_nats", std::isnan(b.information) ? json(nullptr) : json(b.information)}};
}

// One job, in its own process: trains and writes the job's files.
void RunJob(const ExperimentConfig& c, const RunOptions& o, const RunScenes& scenes,
            const HeldOutPool& pool, const RunDir& run, const Progress& progress, const Job& j) {
  const StyleConfig& s = c.styles[j.style];
  TrainOptions t;
  t.config = TrainConfigFor(c, j.style, j.cost);
  t.label_log = run.Path("labels/" + j.key + ".jsonl");
  t.replay = ReadLabelLog(t.label_log);
  const auto& pairs = pool.pairs[j.style];
  t.evaluate = [&pairs](const StyleCost& sc) {
    return pairs.empty()
               ? std::nan("")
               : PreferenceAccuracy([&](const WaypointStates& w) { return sc.Score(w); }, pairs);
  };
  RaterSetup rs;
  rs.style = s.name;
  rs.traits = s.traits;
  rs.seed = Fnv1a(c.seed, "rater/" + j.key);
  rs.run_dir = run.dir();
  rs.job = j.key;
  rs.undo_window_s = o.undo_window_s;
  rs.progress = [&progress](const std::string& m) { progress("%s", m.c_str()); };
  const std::unique_ptr<Rater> rater =
      MakeRater(s.rater, rs, "styles[" + std::to_string(j.style) + "].rater");
  const auto t_job = std::chrono::steady_clock::now();
  json batches = json::array(), times = json::array();
  int asked = 0, replayed = 0;
  const TrainResult r =
      TrainStyleCost(t, TrainingScenes(scenes), rater.get(), [&](const BatchLog& b) {
        asked += b.asked;
        replayed += b.replayed;
        const double eta = Since(t_job) / b.labels * (s.labels - b.labels);
        progress(
            "%s/%s: %d/%d labels (batch %d, %d asked, %d from the log), held-out accuracy "
            "%.2f, ETA %.0f s",
            s.name.c_str(), j.cost.c_str(), b.labels, s.labels, b.batch, b.asked, b.replayed,
            b.heldout_accuracy, eta);
        batches.push_back(BatchRow(b));
        times.push_back({{"batch", b.batch},
                         {"plan_ms", b.plan_ms},
                         {"execute_ms", b.execute_ms},
                         {"rate_ms", b.rate_ms},
                         {"fit_s", b.fit.seconds}});
      });
  rater->Finish();
  run.MakeDir("costs");
  SaveStyleCost(run.Path("costs/" + j.key + ".cost.json"), r.cost, scenes.robot->joint_names);
  const json result = {{"style", s.name},          {"cost", j.cost},
                       {"labels", r.pairs.size()}, {"rater", rater->Describe()},
                       {"batches", batches},       {"fingerprint", Fingerprint(c)}};
  WriteFileAtomic(run.Path("learning/" + j.key + ".json"), result.dump(1) + "\n");
  WriteFileAtomic(
      run.Path("learning/" + j.key + ".timing.json"),
      json({{"seconds", r.seconds}, {"asked", asked}, {"replayed", replayed}, {"batches", times}})
              .dump(1) +
          "\n");
}

bool Finished(const ExperimentConfig& c, const RunDir& run, const Job& j) {
  const std::string res = run.Path("learning/" + j.key + ".json");
  if (!PathExists(res) || !PathExists(run.Path("costs/" + j.key + ".cost.json"))) return false;
  // A result that is not what this run writes (hand-edited, damaged) is not finished: the job
  // runs again, taking its answers from the label log.
  const json r = ReadJsonFile(res, "a learning result");
  const auto text = [&](const char* k) { return r.contains(k) && r[k].is_string(); };
  if (!r.is_object() || !text("fingerprint") || !text("style") || !text("cost") ||
      !r.contains("labels") || !r["labels"].is_number_integer() || !r.contains("batches") ||
      !r["batches"].is_array())
    return false;
  for (const json& b : r["batches"])
    if (!b.is_object() || !b.contains("labels") || !b["labels"].is_number_integer() ||
        !b.contains("training_accuracy") || !b["training_accuracy"].is_number() ||
        !b.contains("heldout_accuracy") ||
        !(b["heldout_accuracy"].is_number() || b["heldout_accuracy"].is_null()))
      return false;
  if (r["style"] != c.styles[j.style].name || r["cost"] != j.cost) return false;
  // The cost file must load and be for this run's T (else the job is learned again).
  return r["fingerprint"].get<std::string>() == Fingerprint(c);
}

// Collects the jobs' results into out (and the files into run's list).
void LoadResults(const ExperimentConfig& c, const std::vector<Job>& all,
                 const std::set<std::string>& ran, const RunScenes& scenes, RunDir* run,
                 LearnedCosts* out) {
  for (const Job& j : all) {
    const std::string ef = run->Path("learning/" + j.key + ".error");
    if (PathExists(ef)) fs::remove(ef);
    const std::string cost_path = run->Path("costs/" + j.key + ".cost.json");
    out->costs[j.key] = LoadStyleCost(cost_path, scenes.robot);
    const int learned_T = out->costs[j.key].model->T();  // 0: any
    if (learned_T > 0 && learned_T != c.train.T)
      throw InputError(cost_path +
                       ": T: the cost was learned for T = " + std::to_string(learned_T) +
                       " waypoints, this run plans with T = " + std::to_string(c.train.T) +
                       " (the file was edited; give --fresh)");
    out->results[j.key] =
        ReadJsonFile(run->Path("learning/" + j.key + ".json"), "a learning result");
    run->Wrote("labels/" + j.key + ".jsonl");
    run->Wrote("costs/" + j.key + ".cost.json");
    run->Wrote("learning/" + j.key + ".json");
    const std::string tf = run->Path("learning/" + j.key + ".timing.json");
    if (PathExists(tf)) {
      const json tj = ReadJsonFile(tf, "a learning timing");
      out->timing["learning"][j.key] = tj;
      const auto count = [&](const char* k) { return static_cast<int>(JsonIntOr(tj, k)); };
      if (ran.count(j.key)) {
        out->labels_asked += count("asked");
        out->labels_replayed += count("replayed");
      }
      run->Wrote("learning/" + j.key + ".timing.json");
    }
  }
}

}  // namespace

LearnedCosts LearnStyleCosts(const ExperimentConfig& c, const RunOptions& o,
                             const RunScenes& scenes, const HeldOutPool& pool, RunDir* run,
                             const Progress& progress, ServerProcess* server) {
  const auto t = std::chrono::steady_clock::now();
  std::vector<Job> all, todo;
  std::set<std::string> ran;  // jobs run by this invocation
  bool any_human = false;
  for (size_t st = 0; st < c.styles.size(); ++st)
    for (const std::string& cost : c.LearnedCosts())
      all.push_back({st, cost, c.styles[st].name + "_" + cost});
  for (const Job& j : all) {
    if (Finished(c, *run, j)) {
      progress("%s/%s: already learned in this run directory", c.styles[j.style].name.c_str(),
               j.cost.c_str());
      continue;
    }
    ran.insert(j.key);
    todo.push_back(j);
  }
  int jobs = o.jobs >= 0 ? o.jobs : c.jobs;
  if (jobs <= 0) jobs = std::max(1, static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN)));
  run->MakeDir("labels");
  run->MakeDir("learning");
  LearnedCosts out;
  for (const StyleConfig& s : c.styles) any_human |= s.rater.kind == RaterKind::kHuman;
  if (any_human) {
    {  // closed before any fork: an SQLite connection must not cross one
      LabelDb db(PeopleDbPath(run->dir()));
      for (const Job& j : all)
        if (c.styles[j.style].rater.kind == RaterKind::kHuman) {
          db.RegisterJob(j.key, c.styles[j.style].name, c.styles[j.style].labels);
          db.SetJobStatus(j.key, ran.count(j.key) ? "preparing" : "done");
        }
    }
    run->Wrote("people.sqlite");
    ServerOptions so = o.server;
    so.online = c.online;  // a crowd labeler's quota and completion code
    out.label_url = server->Start(so, run->dir());
    // Always printed (also with --quiet): a person has to open it.
    const std::string m = "labeling page: " + out.label_url + "\n";
    if (::write(2, m.data(), m.size()) < 0) {
    }
    if (o.on_serving) o.on_serving(out.label_url);
  }
  std::vector<PoolJob> pj;
  for (const Job& j : todo) pj.push_back({j.key, c.styles[j.style].name + "/" + j.cost});
  JobPoolOptions po;
  po.parallel = jobs;
  po.watched = server->pid();
  po.on_watched_exit = [server] { server->Forget(); };
  po.error_file = [run](const std::string& key) { return run->Path("learning/" + key + ".error"); };
  po.on_start = [&](const PoolJob& p, pid_t pid) {
    const Job* j = &todo[&p - pj.data()];
    progress("%s/%s: learning from %d labels (process %d)", c.styles[j->style].name.c_str(),
             j->cost.c_str(), c.styles[j->style].labels, static_cast<int>(pid));
  };
  RunJobPool(
      pj, [&](size_t i) { RunJob(c, o, scenes, pool, *run, progress, todo[i]); }, po);
  LoadResults(c, all, ran, scenes, run, &out);
  out.timing["learning_s"] = Since(t);
  out.timing["jobs"] = jobs;
  return out;
}

}  // namespace stylecost
