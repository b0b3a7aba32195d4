// The experiment runner (see experiment.h).
#include "learn/experiment.h"

#include <fcntl.h>
#include <mujoco/mujoco.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <ctime>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/file_util.h"
#include "core/trajectory_io.h"
#include "learn/fnv.h"
#include "learn/human_rater.h"
#include "learn/label_db.h"
#include "learn/study.h"
#include "learn/trainer.h"
#include "sim/video.h"
#include "tasks/task.h"

namespace stylecost {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using nlohmann::json;

double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string Iso8601Now() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

// Stable seeds for named jobs.
uint64_t Mix(uint64_t seed, const std::string& s) { return Fnv1a(seed, s); }

std::string Shell(const std::string& cmd) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return out;
  char buf[256];
  while (fgets(buf, sizeof buf, p)) out += buf;
  pclose(p);
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out;
}

// The configuration that decides the results: what a resumed run must share with the first.
std::string Fingerprint(const ExperimentConfig& c) {
  json j = ToJson(c);
  j.erase("file");
  j.erase("jobs");
  j["output"].erase("dir");
  j.erase("video");
  return j.dump();
}

std::string Num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

std::optional<std::vector<std::string>> RunReportScript(const std::string& dir, bool plots,
                                                        bool report, std::string* output) {
  const std::string script = std::string(STYLECOST_SOURCE_DIR) + "/tools/report.py";
  // Debian's interpreter, where python3-matplotlib and python3-scipy are installed.
  const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string cmd = python + " '" + script + "' '" + dir + "'" +
                          (plots ? "" : " --no-plots") + (report ? "" : " --no-report");
  const std::string out = Shell(cmd + " 2>&1");
  if (output) *output = out;
  // The script prints the files it wrote as one JSON line at the end.
  const size_t nl = out.rfind('\n');
  const std::string last = nl == std::string::npos ? out : out.substr(nl + 1);
  const json j = json::parse(last, nullptr, false);
  if (j.is_discarded() || !j.contains("files")) return std::nullopt;
  std::vector<std::string> files;
  for (const auto& f : j["files"]) files.push_back(f.get<std::string>());
  return files;
}

void AddToManifest(const std::string& dir, const std::vector<std::string>& files) {
  const std::string path = dir + "/manifest.json";
  json m = ReadJsonFile(path, "the run's manifest");
  std::set<std::string> all;
  for (const auto& f : m.value("files", json::array())) all.insert(f.get<std::string>());
  for (const auto& f : files) all.insert(f);
  m["files"] = std::vector<std::string>(all.begin(), all.end());
  WriteFileAtomic(path, m.dump(1) + "\n");
}

namespace {

struct Scene {
  TaskConfig cfg;
  Task task;
  std::shared_ptr<const MujocoModel> model;
  std::unique_ptr<Planner> planner;
  std::vector<Instance> held_out;
};

// A motion the run planned and executed.
struct Motion {
  std::string task, instance, style, cost;  // style "" and cost "ssd" for the baseline
  Trajectory traj;
  SolveResult result;
  bool planned_ok = false;  // false: the plan failed and the SSD motion stands in
  TrackedMotion tracked;
  MotionTraits traits;
  std::string traj_file, tracked_file, video_file;
  std::string Key() const { return style.empty() ? "ssd" : style + "_" + cost; }
};

class Run {
 public:
  Run(const ExperimentConfig& c, const RunOptions& o) : c_(c), o_(o) {}
  ~Run() { StopServer(); }
  RunSummary Go();

 private:
  void Progress(const char* fmt, ...) __attribute__((format(printf, 2, 3)));
  std::string Path(const std::string& rel) const { return dir_ + "/" + rel; }
  void Wrote(const std::string& rel) { files_.insert(rel); }
  void Write(const std::string& rel, const std::string& content) {
    fs::create_directories(fs::path(Path(rel)).parent_path());
    WriteFileAtomic(Path(rel), content);
    Wrote(rel);
  }
  void Prepare();
  void LoadScenes();
  void HeldOutPool();
  void Learn();
  bool AnyHuman() const {
    for (const StyleConfig& s : c_.styles)
      if (s.rater.kind == "human") return true;
    return false;
  }
  void StartServer();
  void StopServer();
  void RunJob(const StyleConfig& s, const std::string& cost);
  void Evaluate();
  void Studies();
  void WriteWeights();
  void WritePlotData();
  void Report();
  void WriteManifest(const std::string& status);
  double Score(size_t style, const MotionTraits& t) const {
    return -c_.styles[style].traits.Intensity(t);
  }

  const ExperimentConfig& c_;
  RunOptions o_;
  std::string dir_;
  std::string started_;
  Clock::time_point t0_;
  std::vector<Scene> scenes_;
  std::shared_ptr<const RobotModel> robot_;
  // Held-out labelled pairs per style: the learning curves and held-out accuracy.
  std::vector<std::vector<LabeledPair>> heldout_pairs_;
  std::vector<Motion> ssd_;                 // SSD motion per held-out instance (pool origin)
  std::vector<Motion> motions_;             // every evaluated motion
  std::map<std::string, StyleCost> costs_;  // "sad_featurized"
  std::map<std::string, json> learning_;    // job results
  StudyResult study_;
  std::vector<Stimulus> stimuli_;
  std::set<std::string> files_;
  json timing_ = json::object();
  RunSummary summary_;
  pid_t server_pid_ = -1;
};

void Run::Progress(const char* fmt, ...) {
  if (o_.quiet) return;
  char buf[1024];
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  const std::string line = "[" + Num(Since(t0_)) + " s] " + buf + "\n";
  // One write per line: lines of parallel jobs do not interleave.
  if (::write(2, line.data(), line.size()) < 0) return;
}

void Run::Prepare() {
  dir_ = o_.out.empty() ? c_.out : o_.out;
  const std::string fp = Fingerprint(c_);
  const std::string manifest = Path("manifest.json");
  if (fs::exists(dir_) && !fs::is_empty(dir_)) {
    if (o_.fresh) {
      if (!fs::exists(manifest))
        throw InputError(dir_ +
                         ": not empty and holds no stylecost run (manifest.json); refusing "
                         "to delete it with --fresh");
      fs::remove_all(dir_);
    } else {
      if (!fs::exists(manifest))
        throw InputError(dir_ +
                         ": not empty and holds no stylecost run (manifest.json); give "
                         "another --out");
      const json m = ReadJsonFile(manifest, "the run's manifest");
      if (m.value("fingerprint", "") != fp)
        throw InputError(dir_ + ": holds a run of a different configuration (" +
                         m.value("config", json::object()).value("file", std::string("?")) +
                         "); give --fresh to replace it or another --out");
      Progress("resuming the run in %s", dir_.c_str());
    }
  }
  fs::create_directories(dir_);
  started_ = Iso8601Now();
  WriteManifest("running");
}

void Run::LoadScenes() {
  for (const TaskConfig& tc : c_.tasks) {
    Scene s;
    s.cfg = tc;
    s.task = LoadTask(tc.task);
    s.model = MujocoModel::Load(s.task.scene_path);
    PlannerOptions po = c_.planner;
    s.planner = std::make_unique<Planner>(s.model->world(), po);
    const std::vector<Instance> all = ResolveInstances(s.task, s.model->world(), c_.seed);
    for (const std::string& n : tc.held_out)
      for (const Instance& i : all)
        if (i.name == n) s.held_out.push_back(i);
    if (!robot_) robot_ = std::make_shared<RobotModel>(s.model->world().robot);
    if (s.model->world().robot.joint_names != robot_->joint_names)
      throw InputError(c_.file + ": tasks: the scenes of the tasks hold different arms");
    scenes_.push_back(std::move(s));
  }
}

// SSD motions on every held-out instance, and variations of them, executed: the pool of
// held-out pairs that each style's rater labels (noise-free: the lower score wins).
void Run::HeldOutPool() {
  const auto t = Clock::now();
  int n_inst = 0;
  for (const Scene& s : scenes_) n_inst += s.held_out.size();
  const int per = c_.heldout_pairs > 0 ? (c_.heldout_pairs + n_inst - 1) / n_inst : 0;
  // Each pool motion's traits and states once; pairs index them.
  std::vector<MotionTraits> traits;
  std::vector<WaypointStates> states;
  std::vector<std::pair<size_t, size_t>> pool;
  for (Scene& s : scenes_) {
    for (const Instance& inst : s.held_out) {
      Motion m;
      m.task = s.task.name;
      m.instance = inst.name;
      m.cost = "ssd";
      m.result = s.planner->Plan(PlanningCost(nullptr, c_.lambda), inst.start, inst.goal, c_.T,
                                 c_.duration, m.task + "/" + m.instance, &m.traj);
      m.planned_ok = m.result.ok();
      if (!m.planned_ok)
        throw InputError(m.task + "/" + m.instance +
                         ": the SSD baseline cannot be planned: " + m.result.message);
      m.tracked = Execute(*s.model, m.traj);
      m.traits = Traits(m.tracked);
      ssd_.push_back(m);
      if (per == 0) continue;
      std::mt19937_64 rng(Mix(c_.seed, "heldout/" + m.task + "/" + m.instance));
      const auto vars = Variations(m.traj.waypoints, per + 1, s.planner.get(), c_.queries, &rng);
      const size_t first = traits.size();
      auto add = [&](const TrackedMotion& tm) {
        traits.push_back(Traits(tm));
        states.push_back(TrackedStates(tm, robot_->base_position));
      };
      add(m.tracked);
      for (const auto& v : vars) add(Execute(*s.model, Trajectory{v, c_.duration}));
      const size_t n = traits.size() - first;
      for (size_t k = 0; k + 1 < n && static_cast<int>(k) < per; ++k)
        pool.push_back({first + (k % 2 == 0 ? 0 : k), first + k + 1});
    }
  }
  heldout_pairs_.assign(c_.styles.size(), {});
  for (size_t st = 0; st < c_.styles.size(); ++st) {
    for (const auto& [a, b] : pool) {
      const double sa = Score(st, traits[a]), sb = Score(st, traits[b]);
      if (std::abs(sa - sb) < 1e-9) continue;
      LabeledPair p;
      p.a = states[a];
      p.b = states[b];
      p.choice = sa < sb ? Choice::kA : Choice::kB;
      heldout_pairs_[st].push_back(p);
    }
  }
  timing_["heldout_pool_s"] = Since(t);
  Progress("held-out set: %zu SSD motions, %zu labelled pairs per style (%.1f s)", ssd_.size(),
           pool.size(), Since(t));
}

// The labeling page's server runs in its own process, forked before the learning jobs, with its
// own database connection; it reports its URL (or why it could not bind) through a pipe.
void Run::StartServer() {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    close(fds[0]);
    std::string msg;
    try {
      ServerOptions so = o_.server;
      so.run_dir = dir_;
      so.label = true;
      WebServer ws(so);
      ws.Bind();
      msg = "OK " + ws.Url("/label") + "\n";
      if (::write(fds[1], msg.data(), msg.size()) < 0) _exit(1);
      close(fds[1]);
      ws.Serve();
      _exit(0);
    } catch (const std::exception& e) {
      msg = std::string("ERR ") + e.what() + "\n";
      if (::write(fds[1], msg.data(), msg.size()) < 0) _exit(1);
      _exit(2);
    }
  }
  close(fds[1]);
  std::string line;
  char buf[512];
  ssize_t n;
  while ((n = read(fds[0], buf, sizeof buf)) > 0) {
    line.append(buf, n);
    if (line.find('\n') != std::string::npos) break;
  }
  close(fds[0]);
  while (!line.empty() && line.back() == '\n') line.pop_back();
  server_pid_ = pid;
  if (line.rfind("OK ", 0) != 0) {
    StopServer();
    throw InputError(line.rfind("ERR ", 0) == 0 ? line.substr(4)
                                                : "the labeling server did not start");
  }
  const std::string url = line.substr(3);
  timing_["label_url"] = url;
  // Always printed (also with --quiet): a person has to open it.
  const std::string m = "labeling page: " + url + "\n";
  if (::write(2, m.data(), m.size()) < 0) return;
  if (o_.on_serving) o_.on_serving(url);
}

void Run::StopServer() {
  if (server_pid_ <= 0) return;
  kill(server_pid_, SIGTERM);
  int st;
  waitpid(server_pid_, &st, 0);
  server_pid_ = -1;
}

void Run::RunJob(const StyleConfig& s, const std::string& cost) {
  const std::string key = s.name + "_" + cost;
  const size_t st = &s - c_.styles.data();
  TrainOptions t;
  t.style = s.name;
  t.kind = cost;
  t.features = s.features;
  t.labels = s.labels;
  t.batch = c_.batch;
  t.lambda = c_.lambda;
  t.T = c_.T;
  t.duration = c_.duration;
  t.tasks.clear();
  for (const Scene& sc : scenes_) {
    t.tasks.push_back(sc.cfg.task);
    t.train_instances[sc.task.name] = sc.cfg.train;
  }
  t.l2 = c_.featurized_l2;
  t.nn = c_.neural;
  t.nn.seed = Mix(c_.seed, "nn/" + key);
  t.queries = c_.queries;
  t.planner = c_.planner;
  t.seed = Mix(c_.seed, "queries/" + key);
  t.label_log = Path("labels/" + key + ".jsonl");
  t.replay = ReadLabelLog(t.label_log);
  const auto& pairs = heldout_pairs_[st];
  t.evaluate = [&pairs](const StyleCost& sc) {
    return pairs.empty()
               ? std::nan("")
               : PreferenceAccuracy([&](const WaypointStates& w) { return sc.Score(w); }, pairs);
  };
  std::unique_ptr<Rater> rater;
  if (s.rater.kind == "simulated")
    rater = std::make_unique<SimulatedRater>(s.name, s.traits, s.rater.beta, s.rater.lapse,
                                             Mix(c_.seed, "rater/" + key), s.rater.tie_band);
  else if (s.rater.kind == "external")
    rater = std::make_unique<ExternalRater>(s.rater.command, s.rater.timeout_s);
  else {
    HumanRaterOptions ho;
    ho.run_dir = dir_;
    ho.db = PeopleDbPath(dir_);
    ho.job = key;
    ho.undo_window_s = o_.undo_window_s;
    ho.timeout_s = s.rater.timeout_s;
    ho.progress = [this](const std::string& m) { Progress("%s", m.c_str()); };
    rater = std::make_unique<HumanRater>(ho);
  }
  const auto t_job = Clock::now();
  json batches = json::array(), times = json::array();
  int asked = 0, replayed = 0;
  const TrainResult r = TrainStyleCost(t, rater.get(), [&](const BatchLog& b) {
    asked += b.asked;
    replayed += b.replayed;
    const double el = Since(t_job);
    const double eta = el / b.labels * (s.labels - b.labels);
    Progress(
        "%s/%s: %d/%d labels (batch %d, %d asked, %d from the log), held-out accuracy %.2f, "
        "ETA %.0f s",
        s.name.c_str(), cost.c_str(), b.labels, s.labels, b.batch, b.asked, b.replayed,
        b.heldout_accuracy, eta);
    batches.push_back({{"batch", b.batch},
                       {"labels", b.labels},
                       {"task", b.task},
                       {"instance", b.instance},
                       {"plan_status", b.plan_status},
                       {"heldout_accuracy",
                        std::isnan(b.heldout_accuracy) ? json(nullptr) : json(b.heldout_accuracy)},
                       {"training_accuracy", b.fit.accuracy},
                       {"training_loss", b.fit.loss}});
    times.push_back({{"batch", b.batch},
                     {"plan_ms", b.plan_ms},
                     {"execute_ms", b.execute_ms},
                     {"rate_ms", b.rate_ms},
                     {"fit_s", b.fit.seconds}});
  });
  if (auto* h = dynamic_cast<HumanRater*>(rater.get())) h->Done();
  fs::create_directories(Path("costs"));
  SaveStyleCost(Path("costs/" + key + ".cost.json"), r.cost, robot_->joint_names);
  json result = {{"style", s.name},          {"cost", cost},
                 {"labels", r.pairs.size()}, {"rater", rater->Describe()},
                 {"batches", batches},       {"fingerprint", Fingerprint(c_)}};
  fs::create_directories(Path("learning"));
  WriteFileAtomic(Path("learning/" + key + ".json"), result.dump(1) + "\n");
  WriteFileAtomic(
      Path("learning/" + key + ".timing.json"),
      json({{"seconds", r.seconds}, {"asked", asked}, {"replayed", replayed}, {"batches", times}})
              .dump(1) +
          "\n");
}

void Run::Learn() {
  const auto t = Clock::now();
  struct Job {
    const StyleConfig* style;
    std::string cost;
    std::string key;
  };
  std::deque<Job> todo;
  std::vector<Job> all;
  std::set<std::string> ran;  // jobs run by this invocation
  for (const StyleConfig& s : c_.styles)
    for (const std::string& cost : c_.LearnedCosts())
      all.push_back({&s, cost, s.name + "_" + cost});
  for (const Job& j : all) {
    const std::string res = Path("learning/" + j.key + ".json");
    bool done = false;
    if (fs::exists(res) && fs::exists(Path("costs/" + j.key + ".cost.json"))) {
      const json r = ReadJsonFile(res, "a learning result");
      done = r.value("fingerprint", "") == Fingerprint(c_);
    }
    if (!done) ran.insert(j.key);
    if (done)
      Progress("%s/%s: already learned in this run directory", j.style->name.c_str(),
               j.cost.c_str());
    else
      todo.push_back(j);
  }
  int jobs = o_.jobs >= 0 ? o_.jobs : c_.jobs;
  if (jobs <= 0) jobs = std::max(1, static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN)));
  fs::create_directories(Path("labels"));
  fs::create_directories(Path("learning"));
  if (AnyHuman()) {
    {  // closed before any fork: an SQLite connection must not cross one
      LabelDb db(PeopleDbPath(dir_));
      for (const Job& j : all)
        if (j.style->rater.kind == "human") {
          db.RegisterJob(j.key, j.style->name, j.style->labels);
          db.SetJobStatus(j.key, ran.count(j.key) ? "preparing" : "done");
        }
    }
    Wrote("people.sqlite");
    StartServer();
  }
  // Each job runs in its own process (fork): Ipopt/MUMPS, MuJoCo's callbacks and the raters
  // keep no shared state between jobs, and a job's results depend only on its own seed.
  std::map<pid_t, Job> running;
  std::string first_error;
  int first_code = 0;
  while (!todo.empty() || !running.empty()) {
    while (first_error.empty() && !todo.empty() && static_cast<int>(running.size()) < jobs) {
      Job j = todo.front();
      todo.pop_front();
      std::fflush(stdout);
      std::fflush(stderr);
      const pid_t pid = fork();
      if (pid < 0) throw std::runtime_error("fork failed");
      if (pid == 0) {
        prctl(PR_SET_PDEATHSIG, SIGKILL);  // a killed run leaves no job behind
        if (getppid() == 1) _exit(3);
        int code = 0;
        std::string msg;
        try {
          RunJob(*j.style, j.cost);
        } catch (const RaterError& e) {
          code = 4;
          msg = e.what();
        } catch (const InputError& e) {
          code = 2;
          msg = e.what();
        } catch (const std::exception& e) {
          code = 3;
          msg = e.what();
        }
        if (code != 0) {
          try {
            WriteFileAtomic(Path("learning/" + j.key + ".error"), msg + "\n");
          } catch (...) {
          }
        }
        _exit(code);
      }
      Progress("%s/%s: learning from %d labels (process %d)", j.style->name.c_str(), j.cost.c_str(),
               j.style->labels, static_cast<int>(pid));
      running[pid] = j;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) break;
    if (pid == server_pid_) {  // nobody can answer the jobs waiting for people now
      server_pid_ = -1;
      for (const auto& [jp, jj] : running) kill(jp, SIGKILL);
      for (size_t k = 0; k < running.size(); ++k) waitpid(-1, nullptr, 0);
      throw std::runtime_error("the labeling server stopped (status " + std::to_string(status) +
                               "); run the same command again to resume");
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const Job j = it->second;
    running.erase(it);
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    if (code != 0 && first_error.empty()) {
      const std::string ef = Path("learning/" + j.key + ".error");
      std::string msg = fs::exists(ef)
                            ? ReadFile(ef)
                            : "the job's process died (status " + std::to_string(code) + ")";
      while (!msg.empty() && msg.back() == '\n') msg.pop_back();
      first_error = j.style->name + "/" + j.cost + ": " + msg;
      first_code = code;
    }
  }
  if (!first_error.empty()) {
    if (first_code == 4) throw RaterError(first_error);
    if (first_code == 2) throw InputError(first_error);
    throw std::runtime_error(first_error);
  }
  for (const Job& j : all) {
    const std::string ef = Path("learning/" + j.key + ".error");
    if (fs::exists(ef)) fs::remove(ef);
    costs_[j.key] = LoadStyleCost(Path("costs/" + j.key + ".cost.json"), robot_);
    learning_[j.key] = ReadJsonFile(Path("learning/" + j.key + ".json"), "a learning result");
    Wrote("labels/" + j.key + ".jsonl");
    Wrote("costs/" + j.key + ".cost.json");
    Wrote("learning/" + j.key + ".json");
    const std::string tf = Path("learning/" + j.key + ".timing.json");
    if (fs::exists(tf)) {
      const json tj = ReadJsonFile(tf, "a learning timing");
      timing_["learning"][j.key] = tj;
      if (ran.count(j.key)) {
        summary_.labels_asked += tj.value("asked", 0);
        summary_.labels_replayed += tj.value("replayed", 0);
      }
      Wrote("learning/" + j.key + ".timing.json");
    }
  }
  timing_["learning_s"] = Since(t);
  timing_["jobs"] = jobs;
}

void Run::Evaluate() {
  const auto t = Clock::now();
  size_t k_ssd = 0;
  double render_s = 0;
  for (Scene& s : scenes_) {
    std::unique_ptr<Renderer> renderer;
    for (const Instance& inst : s.held_out) {
      Motion& ssd = ssd_[k_ssd++];
      std::vector<Motion> here{ssd};
      for (const StyleConfig& st : c_.styles) {
        for (const std::string& cost : c_.LearnedCosts()) {
          Motion m;
          m.task = s.task.name;
          m.instance = inst.name;
          m.style = st.name;
          m.cost = cost;
          const StyleCost& sc = costs_.at(m.Key());
          const auto tp = Clock::now();
          m.result =
              s.planner->Plan(PlanningCost(&sc, c_.lambda), inst.start, inst.goal, c_.T,
                              c_.duration, m.task + "/" + m.instance + " " + m.Key(), &m.traj);
          timing_["plans_ms"][m.task + "/" + m.instance + "/" + m.Key()] = 1e3 * Since(tp);
          m.planned_ok = m.result.ok();
          ++summary_.plans;
          if (!m.planned_ok) {
            ++summary_.plans_failed;
            summary_.warnings.push_back(m.task + "/" + m.instance + " " + m.Key() + ": " +
                                        ToString(m.result.status) +
                                        "; the SSD motion stands in for it in the studies");
            Progress("warning: %s", summary_.warnings.back().c_str());
            m.traj = ssd.traj;
            m.tracked = ssd.tracked;
          } else {
            m.tracked = Execute(*s.model, m.traj);
          }
          m.traits = Traits(m.tracked);
          here.push_back(std::move(m));
        }
      }
      for (Motion& m : here) {
        const std::string base = m.task + "/" + m.instance + "/" + m.Key();
        if (c_.write_trajectories) {
          TrajectoryFile f;
          f.joint_names = robot_->joint_names;
          f.trajectory = m.traj;
          f.provenance = {{"task", m.task},
                          {"task_file", s.task.file},
                          {"scene", s.task.scene_path},
                          {"instance", m.instance},
                          {"split", "held_out"},
                          {"style", m.style.empty() ? json(nullptr) : json(m.style)},
                          {"cost", m.cost},
                          {"lambda", c_.lambda},
                          {"planned_ok", m.planned_ok},
                          {"result", ToJson(m.result)}};
          m.traj_file = "trajectories/" + base + ".json";
          fs::create_directories(fs::path(Path(m.traj_file)).parent_path());
          WriteTrajectoryFile(Path(m.traj_file), f);
          Wrote(m.traj_file);
        }
        if (c_.write_tracked) {
          m.tracked_file = "tracked/" + base + ".json";
          fs::create_directories(fs::path(Path(m.tracked_file)).parent_path());
          WriteTrackedFile(Path(m.tracked_file), m.tracked,
                           {{"task", m.task}, {"instance", m.instance}, {"cost", m.Key()}});
          Wrote(m.tracked_file);
        }
        const std::string video = o_.video.empty() ? c_.video : o_.video;
        if (video != "off") {
          const auto tr = Clock::now();
          const RenderPreset preset = video == "study" ? RenderPreset::kStudy : RenderPreset::kFast;
          if (!renderer)
            renderer = std::make_unique<Renderer>(*s.model, 640, 480, 1, preset, "front");
          m.video_file = "videos/" + base + ".mp4";
          fs::create_directories(fs::path(Path(m.video_file)).parent_path());
          ClipOptions co;
          co.preset = preset;
          RenderClip(renderer.get(), {&m.tracked}, {""}, Path(m.video_file), co);
          Wrote(m.video_file);
          render_s += Since(tr);
        }
      }
      Progress("evaluated %s/%s: %zu motions", s.task.name.c_str(), inst.name.c_str(), here.size());
      for (Motion& m : here) motions_.push_back(std::move(m));
    }
  }
  timing_["evaluation_s"] = Since(t);
  timing_["render_s"] = render_s;
}

void Run::Studies() {
  std::vector<std::string> styles, tasks;
  for (const auto& s : c_.styles) styles.push_back(s.name);
  for (const auto& s : scenes_) tasks.push_back(s.task.name);
  for (const Motion& m : motions_) {
    Stimulus st{m.task, m.instance, m.style, m.cost, {}};
    for (size_t k = 0; k < styles.size(); ++k) st.score.push_back(Score(k, m.traits));
    stimuli_.push_back(st);
  }
  study_ = RunStudies(styles, c_.LearnedCosts(), tasks, stimuli_, c_.study1_participants,
                      c_.study2_participants, c_.participants, Mix(c_.seed, "studies"));
}

void Run::WriteWeights() {
  std::vector<std::string> cols;
  for (const StyleConfig& s : c_.styles) {
    auto it = costs_.find(s.name + "_featurized");
    if (it == costs_.end()) continue;
    for (const auto& l : it->second.featurized->WeightLabels())
      if (std::find(cols.begin(), cols.end(), l) == cols.end()) cols.push_back(l);
  }
  if (cols.empty()) return;
  std::string csv = "style";
  std::string md = "| style |";
  for (const auto& l : cols) {
    csv += "," + l;
    md += " " + l + " |";
  }
  csv += ",bt_scale\n";
  md += " bt_scale |\n|---|";
  for (size_t i = 0; i <= cols.size(); ++i) md += "---|";
  md += "\n";
  for (const StyleConfig& s : c_.styles) {
    auto it = costs_.find(s.name + "_featurized");
    if (it == costs_.end()) continue;
    const auto labels = it->second.featurized->WeightLabels();
    const Eigen::VectorXd& w = it->second.featurized->weights();
    csv += s.name;
    md += "| w_" + s.name + " |";
    for (const auto& l : cols) {
      const auto p = std::find(labels.begin(), labels.end(), l);
      const std::string v = p == labels.end() ? "" : Num(w[p - labels.begin()]);
      csv += "," + v;
      md += " " + v + " |";
    }
    const double bt = it->second.training.value("bt_scale", 0.0);
    csv += "," + Num(bt) + "\n";
    md += " " + Num(bt) + " |\n";
  }
  Write("weights.csv", csv);
  Write("weights.md", md);
}

// Series for the plots: end-effector position and speed at 50 Hz over the motion.
void Run::WritePlotData() {
  json j = json::array();
  for (const Motion& m : motions_) {
    json t = json::array(), x = json::array(), y = json::array(), z = json::array(),
         v = json::array();
    const int n = m.tracked.num_steps();
    const int stride = std::max(1, static_cast<int>(std::lround(0.02 / m.tracked.report.dt)));
    for (int k = 0; k < n; k += stride) {
      if (m.tracked.time[k] > m.traj.duration + 1e-9) break;
      const EeState& e = m.tracked.ee[k];
      t.push_back(m.tracked.time[k]);
      x.push_back(e.position.x());
      y.push_back(e.position.y());
      z.push_back(e.position.z());
      v.push_back(e.velocity.norm());
    }
    j.push_back({{"task", m.task},
                 {"instance", m.instance},
                 {"style", m.style.empty() ? json(nullptr) : json(m.style)},
                 {"cost", m.cost},
                 {"planned_ok", m.planned_ok},
                 {"t_s", t},
                 {"x_m", x},
                 {"y_m", y},
                 {"z_m", z},
                 {"speed_m_s", v},
                 {"video", m.video_file.empty() ? json(nullptr) : json(m.video_file)}});
  }
  Write("plot_data.json",
        json({{"base_position_m",
               {robot_->base_position.x(), robot_->base_position.y(), robot_->base_position.z()}},
              {"motions", j}})
                .dump() +
            "\n");
}

void Run::Report() {
  std::vector<std::string> styles;
  for (const auto& s : c_.styles) styles.push_back(s.name);
  const std::vector<std::string> costs = c_.costs;
  json metrics;
  metrics["experiment"] = c_.name;
  metrics["seed"] = c_.seed;
  // Learning.
  std::string lc = "style,cost,labels,heldout_accuracy,training_accuracy\n";
  for (const auto& [key, r] : learning_) {
    json entry = {{"style", r["style"]}, {"cost", r["cost"]}, {"labels", r["labels"]}};
    json curve = json::array();
    for (const auto& b : r["batches"]) {
      curve.push_back({{"labels", b["labels"]},
                       {"heldout_accuracy", b["heldout_accuracy"]},
                       {"training_accuracy", b["training_accuracy"]}});
      lc += r["style"].get<std::string>() + "," + r["cost"].get<std::string>() + "," +
            std::to_string(b["labels"].get<int>()) + "," +
            (b["heldout_accuracy"].is_null() ? "" : Num(b["heldout_accuracy"].get<double>())) +
            "," + Num(b["training_accuracy"].get<double>()) + "\n";
    }
    entry["heldout_accuracy"] = curve.empty() ? json(nullptr) : curve.back()["heldout_accuracy"];
    entry["heldout_pairs"] =
        heldout_pairs_[std::find(styles.begin(), styles.end(), r["style"].get<std::string>()) -
                       styles.begin()]
            .size();
    entry["curve"] = curve;
    metrics["learning"].push_back(entry);
  }
  Write("learning_curve.csv", lc);
  {
    json w = json::object();
    for (const auto& [key, sc] : costs_)
      if (sc.featurized) {
        const auto labels = sc.featurized->WeightLabels();
        for (size_t i = 0; i < labels.size(); ++i)
          w[sc.style][labels[i]] = sc.featurized->weights()[i];
      }
    metrics["featurized_weights"] = w;
  }
  // Plans and motions.
  std::string pc =
      "task,instance,style,cost,status,planned_ok,iterations,min_clearance_m,"
      "tracking_ok,max_joint_error_rad";
  for (const auto& n : TraitWeights::Names()) pc += "," + n;
  for (const auto& s : styles) pc += ",score_" + s;
  pc += "\n";
  for (size_t i = 0; i < motions_.size(); ++i) {
    const Motion& m = motions_[i];
    const double tv[] = {m.traits.lift,
                         m.traits.pointing_up,
                         m.traits.peak_speed,
                         m.traits.pause_fraction,
                         static_cast<double>(m.traits.speed_peaks),
                         m.traits.jerk};
    json traits = json::object();
    for (size_t k = 0; k < TraitWeights::Names().size(); ++k)
      traits[TraitWeights::Names()[k]] = tv[k];
    json scores = json::object();
    for (size_t k = 0; k < styles.size(); ++k) scores[styles[k]] = stimuli_[i].score[k];
    metrics["motions"].push_back({{"task", m.task},
                                  {"instance", m.instance},
                                  {"style", m.style.empty() ? json(nullptr) : json(m.style)},
                                  {"cost", m.cost},
                                  {"status", ToString(m.result.status)},
                                  {"planned_ok", m.planned_ok},
                                  {"iterations", m.result.iterations},
                                  {"min_clearance_m", m.result.check.min_clearance},
                                  {"tracking_ok", m.tracked.report.ok()},
                                  {"max_joint_error_rad", m.tracked.report.max_joint_error},
                                  {"traits", traits},
                                  {"scores", scores},
                                  {"trajectory", m.traj_file},
                                  {"tracked", m.tracked_file},
                                  {"video", m.video_file}});
    pc += m.task + "," + m.instance + "," + m.style + "," + m.cost + "," +
          ToString(m.result.status) + "," + (m.planned_ok ? "1" : "0") + "," +
          std::to_string(m.result.iterations) + "," + Num(m.result.check.min_clearance) + "," +
          (m.tracked.report.ok() ? "1" : "0") + "," + Num(m.tracked.report.max_joint_error);
    for (double v : tv) pc += "," + Num(v);
    for (const auto& s : styles) pc += "," + Num(scores[s].get<double>());
    pc += "\n";
  }
  Write("motions.csv", pc);
  // Studies: raw rows.
  std::string r1 =
      "participant,beta,task,instance,group_style,cost,motion_style,rated_style,rating\n";
  for (const RatingRow& r : study_.ratings)
    r1 += std::to_string(r.participant) + "," +
          Num(study_.study1_participants[r.participant - 1].beta) + "," + r.task + "," +
          r.instance + "," + r.group_style + "," + r.cost + "," + r.motion_style + "," +
          r.rated_style + "," + std::to_string(r.rating) + "\n";
  Write("study1_ratings.csv", r1);
  std::string c1 = "participant,task,instance,style,chosen_cost\n";
  for (const ChoiceRow& r : study_.choices)
    c1 += std::to_string(r.participant) + "," + r.task + "," + r.instance + "," + r.style + "," +
          r.chosen_cost + "\n";
  Write("study1_choices.csv", c1);
  std::string r2 =
      "participant,task,instance,set_cost,ranked_style,motion_cost,motion_style,position,score\n";
  for (const RankRow& r : study_.ranks)
    r2 += std::to_string(r.participant) + "," + r.task + "," + r.instance + "," + r.set_cost + "," +
          r.ranked_style + "," + r.motion_cost + "," + r.motion_style + "," +
          std::to_string(r.position) + "," + std::to_string(r.score) + "\n";
  Write("study2_ranks.csv", r2);
  // Study summaries: style rating = the rating on the style the motion's cost was learned for;
  // SSD motions are rated in every style's group, on that group's style.
  auto mean_se = [](const std::vector<double>& v) {
    double m = 0, s = 0;
    for (double x : v) m += x;
    m /= std::max<size_t>(1, v.size());
    for (double x : v) s += (x - m) * (x - m);
    const double se = v.size() > 1 ? std::sqrt(s / (v.size() - 1) / v.size()) : 0;
    return std::make_pair(m, se);
  };
  for (const auto& s : styles) {
    for (const auto& c : costs) {
      std::vector<double> v;
      for (const RatingRow& r : study_.ratings)
        if (r.group_style == s && r.cost == c && r.rated_style == s) v.push_back(r.rating);
      const auto [m, se] = mean_se(v);
      int chosen = 0, groups = 0;
      for (const ChoiceRow& r : study_.choices)
        if (r.style == s) {
          ++groups;
          chosen += r.chosen_cost == c;
        }
      metrics["study1"]["style_rating"].push_back(
          {{"style", s}, {"cost", c}, {"mean", m}, {"se", se}, {"n", v.size()}});
      metrics["study1"]["forced_choice"].push_back(
          {{"style", s},
           {"cost", c},
           {"fraction", groups ? double(chosen) / groups : 0.0},
           {"chosen", chosen},
           {"n", groups}});
      std::vector<double> sc;
      for (const RankRow& r : study_.ranks)
        if (r.ranked_style == s &&
            ((c == "ssd" && r.motion_cost == "ssd") ||
             (c != "ssd" && r.set_cost == c && r.motion_cost == c && r.motion_style == s)))
          sc.push_back(r.score);
      const auto [m2, se2] = mean_se(sc);
      metrics["study2"]["ranking_score"].push_back(
          {{"style", s}, {"cost", c}, {"mean", m2}, {"se", se2}, {"n", sc.size()}});
    }
  }
  metrics["study1"]["participants"] = study_.study1_participants.size();
  metrics["study2"]["participants"] = study_.study2_participants.size();
  metrics["study1"]["design"] =
      "task between subjects (participant p sees task p mod #tasks); groups {featurized, neural, "
      "ssd} per style and held-out instance";
  metrics["study2"]["design"] =
      "all within; per task instance and learned cost type, rank the motions of every style plus "
      "SSD for each style; score = n + 1 - position";
  json part = json::array();
  for (const auto& p : study_.study1_participants)
    part.push_back(
        {{"study", 1}, {"id", p.id}, {"beta", p.beta}, {"lapse", p.lapse}, {"bias", p.bias}});
  for (const auto& p : study_.study2_participants)
    part.push_back(
        {{"study", 2}, {"id", p.id}, {"beta", p.beta}, {"lapse", p.lapse}, {"bias", p.bias}});
  metrics["participants"] = part;
  metrics["standardization"] = {{"styles", styles}, {"mean", study_.mean}, {"sd", study_.sd}};
  metrics["plans"] = {{"total", summary_.plans}, {"failed", summary_.plans_failed}};
  metrics["warnings"] = summary_.warnings;
  Write("metrics.json", metrics.dump(1) + "\n");
  WriteWeights();
  WritePlotData();
  // Plots, statistics and the report: tools/report.py (matplotlib, scipy).
  if (c_.plots || c_.report) {
    const auto t = Clock::now();
    std::string out;
    const auto files = RunReportScript(dir_, c_.plots, c_.report, &out);
    if (!files) {
      summary_.warnings.push_back("plots and report failed (tools/report.py): " + out);
      Progress("warning: %s", summary_.warnings.back().c_str());
    } else {
      for (const auto& f : *files) Wrote(f);
    }
    timing_["report_s"] = Since(t);
  }
}

void Run::WriteManifest(const std::string& status) {
  json m;
  m["format"] = "stylecost.run";
  m["version"] = 1;
  m["status"] = status;
  m["stylecost_version"] = STYLECOST_VERSION;
  const std::string src = STYLECOST_SOURCE_DIR;
  m["git_commit"] = Shell("git -C '" + src + "' rev-parse HEAD 2>/dev/null");
  m["git_dirty"] =
      !Shell("git -C '" + src + "' status --porcelain --untracked-files=no 2>/dev/null").empty();
  m["config"] = ToJson(c_);
  m["config"]["output"]["dir"] = dir_;
  m["fingerprint"] = Fingerprint(c_);
  m["seed"] = c_.seed;
  m["started"] = started_;
  if (status != "running") m["finished"] = Iso8601Now();
  m["libraries"] = {
      {"mujoco", mj_version()},
      {"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) +
                    "." + std::to_string(EIGEN_MINOR_VERSION)},
      {"nlohmann_json", std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." +
                            std::to_string(NLOHMANN_JSON_VERSION_MINOR) + "." +
                            std::to_string(NLOHMANN_JSON_VERSION_PATCH)}};
  static std::string debian;
  if (debian.empty())
    debian = Shell(
        "dpkg-query -W -f='${Package}=${Version} ' libmujoco-dev coinor-libipopt-dev libfcl-dev "
        "libyaml-cpp-dev libeigen3-dev libavcodec-dev libosmesa6-dev python3-matplotlib "
        "python3-scipy 2>/dev/null");
  m["debian_packages"] = debian;
  m["host"] = Shell("uname -srm");
  m["files"] = std::vector<std::string>(files_.begin(), files_.end());
  m["timing"] = timing_;
  m["summary"] = {{"labels_asked", summary_.labels_asked},
                  {"labels_replayed", summary_.labels_replayed},
                  {"plans", summary_.plans},
                  {"plans_failed", summary_.plans_failed},
                  {"warnings", summary_.warnings}};
  WriteFileAtomic(Path("manifest.json"), m.dump(1) + "\n");
}

RunSummary Run::Go() {
  t0_ = Clock::now();
  Prepare();
  Progress("experiment %s: %zu styles x %zu learned costs, %zu tasks, output %s", c_.name.c_str(),
           c_.styles.size(), c_.LearnedCosts().size(), c_.tasks.size(), dir_.c_str());
  LoadScenes();
  HeldOutPool();
  Learn();
  Evaluate();
  Studies();
  Report();
  StopServer();
  summary_.out_dir = dir_;
  summary_.seconds = Since(t0_);
  timing_["total_s"] = summary_.seconds;
  WriteManifest("complete");
  return summary_;
}

}  // namespace

RunSummary RunExperiment(const ExperimentConfig& c, const RunOptions& o) {
  if (o.human_all) {
    ExperimentConfig h = c;
    for (StyleConfig& s : h.styles) {
      s.rater = RaterConfig();
      s.rater.kind = "human";
      s.rater.timeout_s = 0;
    }
    Run r(h, o);
    return r.Go();
  }
  Run r(c, o);
  return r.Go();
}

}  // namespace stylecost
