#include "tools/cli/sweep_commands.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/dir_lock.h"
#include "core/error.h"
#include "core/file_util.h"
#include "core/process.h"
#include "learn/raters.h"
#include "learn/runner/job_pool.h"
#include "learn/runner/manifest.h"
#include "learn/runner/run_dir.h"
#include "learn/runner/sweep.h"
#include "tools/cli/commands.h"
#include "tools/cli/report_script.h"

namespace stylecost {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string Env(const char* k) {
  const char* v = std::getenv(k);
  return v ? v : "";
}

std::string LogFile(const std::string& dir, int index) {
  char b[32];
  std::snprintf(b, sizeof b, "/logs/%04d.log", index);
  return dir + b;
}

std::string Duration(double s) {
  char b[32];
  if (s < 90)
    std::snprintf(b, sizeof b, "%.0f s", s);
  else if (s < 5400)
    std::snprintf(b, sizeof b, "%.1f min", s / 60);
  else
    std::snprintf(b, sizeof b, "%.1f h", s / 3600);
  return b;
}

std::string ProgramPath(const std::string& given) {
  if (!given.empty()) return fs::absolute(given).string();
  return fs::read_symlink("/proc/self/exe").string();
}

// Runs the unfinished points, `parallel` at a time (the job pool; each point is `program run
// --sweep dir --index i --jobs j`, its output appended to the point's log); returns the number
// that failed.
int RunLocal(const SweepArgs& a, const std::string& dir, const json& m) {
  std::vector<int> todo;
  for (const auto& p : m["points"])
    if (!SweepPointComplete(dir, p)) todo.push_back(p["index"].get<int>());
  const int n = static_cast<int>(m["points"].size());
  const int already = n - static_cast<int>(todo.size());
  const int cores = std::max(1u, std::thread::hardware_concurrency());
  const int jobs = std::max(1, cores / a.parallel);
  const std::string program = ProgramPath(a.program);
  MakeDirectories(dir + "/logs");
  const Progress progress(a.quiet);
  progress(
      "sweep %s: %d points, %d complete before, %d to run, %d at once (learning jobs per point: "
      "%d); "
      "logs in %s/logs/",
      dir.c_str(), n, already, static_cast<int>(todo.size()), a.parallel, jobs, dir.c_str());
  std::vector<PoolJob> pool;
  for (int i : todo) pool.push_back({std::to_string(i), "point " + std::to_string(i)});
  std::map<std::string, std::chrono::steady_clock::time_point> started;
  int done = 0, failed = 0, running = 0;
  double busy_s = 0;  // summed wall time of the points finished here
  JobPoolOptions po;
  po.parallel = a.parallel;
  po.keep_going = true;  // a failed point does not stop the others
  po.on_start = [&](const PoolJob& j, pid_t) {
    started[j.key] = std::chrono::steady_clock::now();
    ++running;
  };
  po.on_exit = [&](const PoolJob& j, int code) {
    const int i = std::stoi(j.key);
    const double s = Since(started[j.key]);
    busy_s += s;
    --running;
    const bool ok = code == 0 || code == 1;  // 1: complete, some plans failed
    ++(ok ? done : failed);
    const int left = static_cast<int>(todo.size()) - done - failed;
    const double eta = done + failed > 0 ? busy_s / (done + failed) * left / a.parallel : 0;
    progress("point %d %s in %.1f s (exit %d)%s; %d/%zu done, %d failed, %d running, ETA %s", i,
             ok ? "finished" : "FAILED", s, code, ok ? "" : (" - see " + LogFile(dir, i)).c_str(),
             done, todo.size(), failed, running, Duration(eta).c_str());
  };
  RunJobPool(
      pool,
      [&](size_t k) {
        const int i = todo[k];
        const int fd = open(LogFile(dir, i).c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
        if (fd >= 0) {
          dup2(fd, 1);
          dup2(fd, 2);
          close(fd);
        }
        const std::vector<std::string> args{
            program,           "run",    "--sweep",           dir, "--index",
            std::to_string(i), "--jobs", std::to_string(jobs)};
        std::vector<char*> argv;
        for (const auto& s : args) argv.push_back(const_cast<char*>(s.c_str()));
        argv.push_back(nullptr);
        execv(program.c_str(), argv.data());
        std::fprintf(stderr, "cannot run %s\n", program.c_str());
        _exit(3);
      },
      po);
  return failed;
}

std::string SbatchHeader(const SweepArgs& a, const std::string& job, const std::string& out) {
  std::string s = "#!/bin/bash\n#SBATCH --job-name=" + job + "\n#SBATCH --output=" + out + "\n";
  s += "#SBATCH --cpus-per-task=" + std::to_string(a.cpus_per_task) + "\n";
  if (!a.partition.empty()) s += "#SBATCH --partition=" + a.partition + "\n";
  if (!a.time.empty()) s += "#SBATCH --time=" + a.time + "\n";
  if (!a.mem.empty()) s += "#SBATCH --mem=" + a.mem + "\n";
  return s;
}

std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// "0-3%2" or "1,4,7%2": the unfinished points.
std::string ArraySpec(const std::vector<int>& todo, int max_parallel) {
  std::string s;
  bool contiguous = true;
  for (size_t k = 1; k < todo.size(); ++k) contiguous &= todo[k] == todo[k - 1] + 1;
  if (contiguous && todo.size() > 1)
    s = std::to_string(todo.front()) + "-" + std::to_string(todo.back());
  else
    for (size_t k = 0; k < todo.size(); ++k) s += (k ? "," : "") + std::to_string(todo[k]);
  if (max_parallel > 0) s += "%" + std::to_string(max_parallel);
  return s;
}

// Writes DIR/sweep.sbatch, DIR/aggregate.sbatch and DIR/submit.sh; with submit, submits both
// (the aggregation after the array, --dependency=afterany) and prints the job ids.
int RunSlurm(const SweepArgs& a, const std::string& dir, const json& m) {
  std::vector<int> todo;
  for (const auto& p : m["points"])
    if (!SweepPointComplete(dir, p)) todo.push_back(p["index"].get<int>());
  const std::string abs = fs::absolute(dir).lexically_normal().string();
  const std::string program = ProgramPath(a.program);
  MakeDirectories(dir + "/logs");
  const std::string name = fs::path(abs).filename().string();
  if (todo.empty()) {
    std::printf("sweep %s: every point is complete; nothing to submit\n", dir.c_str());
    return RunSweepReportCommand(dir);
  }
  std::string array = SbatchHeader(a, "stylecost-" + name, abs + "/logs/slurm-%A_%a.out");
  array += "#SBATCH --array=" + ArraySpec(todo, a.max_parallel) + "\n";
  array +=
      "# One sweep point per array task: stylecost run --sweep DIR --index TASK_ID.\n"
      "# A finished point is skipped and an interrupted one resumed, so resubmitting\n"
      "# finishes a sweep. Submit with DIR/submit.sh (also queues the aggregation).\n"
      "set -euo pipefail\n"
      "echo \"slurm job ${SLURM_ARRAY_JOB_ID} task ${SLURM_ARRAY_TASK_ID} on $(hostname)\"\n"
      "exec " +
      ShellQuote(program) + " run --sweep " + ShellQuote(abs) +
      " --index \"${SLURM_ARRAY_TASK_ID}\" --jobs \"${SLURM_CPUS_PER_TASK:-1}\"\n";
  SweepArgs one = a;
  one.cpus_per_task = 1;
  std::string agg =
      SbatchHeader(one, "stylecost-" + name + "-report", abs + "/logs/slurm-report-%j.out");
  agg +=
      "# The aggregation: submitted with --dependency=afterany:ARRAY_JOB_ID (DIR/submit.sh).\n"
      "set -euo pipefail\n"
      "exec " +
      ShellQuote(program) + " sweep-report " + ShellQuote(abs) + "\n";
  const std::string submit =
      "#!/bin/bash\n# Submits the sweep's array, then its aggregation after it.\nset -euo "
      "pipefail\n"
      "cd " +
      ShellQuote(abs) +
      "\n"
      "jid=$(sbatch --parsable sweep.sbatch)\n"
      "rid=$(sbatch --parsable --dependency=afterany:${jid%%;*} aggregate.sbatch)\n"
      "echo \"array job ${jid%%;*}, aggregation job ${rid%%;*}\"\n";
  WriteFileAtomic(dir + "/sweep.sbatch", array);
  WriteFileAtomic(dir + "/aggregate.sbatch", agg);
  WriteFileAtomic(dir + "/submit.sh", submit);
  fs::permissions(dir + "/submit.sh", fs::perms::owner_exec | fs::perms::group_exec,
                  fs::perm_options::add);
  std::printf(
      "wrote %s/sweep.sbatch (%zu of %zu points: --array=%s), %s/aggregate.sbatch, %s/submit.sh\n",
      dir.c_str(), todo.size(), m["points"].size(), ArraySpec(todo, a.max_parallel).c_str(),
      dir.c_str(), dir.c_str());
  if (!a.submit) {
    std::printf("submit with: bash %s/submit.sh\n", dir.c_str());
    return 0;
  }
  const auto sbatch = [&](const std::vector<std::string>& args) {
    const ProgramRun r = RunProgram(args, true);
    std::string out = r.output;
    while (!out.empty() && std::isspace(static_cast<unsigned char>(out.back()))) out.pop_back();
    if (r.exit_code != 0)
      throw InputError("sbatch failed (exit " + std::to_string(r.exit_code) + "): " + out);
    const size_t nl = out.rfind('\n');
    std::string id = nl == std::string::npos ? out : out.substr(nl + 1);
    return id.substr(0, id.find(';'));
  };
  const std::string jid = sbatch({"sbatch", "--parsable", abs + "/sweep.sbatch"});
  const std::string rid =
      sbatch({"sbatch", "--parsable", "--dependency=afterany:" + jid, abs + "/aggregate.sbatch"});
  WriteFileAtomic(dir + "/slurm_jobs.json", json({{"array_job", jid},
                                                  {"aggregate_job", rid},
                                                  {"submitted", Iso8601Now()},
                                                  {"points", todo}})
                                                    .dump(1) +
                                                "\n");
  std::printf("submitted: array job %s (%zu points), aggregation job %s (after it)\n", jid.c_str(),
              todo.size(), rid.c_str());
  return 0;
}

}  // namespace

int RunSweepCommand(const SweepArgs& a) {
  if (a.local && a.slurm) throw InputError("give --local or --slurm, not both");
  if (a.submit && !a.slurm) throw InputError("--submit: only with --slurm");
  // One sweep process per directory (points lock their own run directories).
  if (PathExists(a.out) && !IsDirectory(a.out))
    throw InputError(a.out + ": is a file; expected a sweep directory (-o)");
  // The directories the lock creates (-o and missing parents, deepest first): a refused sweep
  // file removes them again (rmdir: what another process put there stays), so it leaves nothing.
  std::vector<fs::path> made;
  for (fs::path p = fs::absolute(a.out).lexically_normal(); !p.empty() && !PathExists(p.string());
       p = p.parent_path()) {
    if (!p.filename().empty()) made.push_back(p);
    if (p == p.parent_path()) break;
  }
  auto lock = DirLock::AcquireChecked(a.out, "stylecost sweep", [&] {
    if (!SweepDirEmpty(a.out) && !PathExists(a.out + "/sweep.json"))
      throw InputError(a.out + ": not empty and holds no sweep (sweep.json); give another -o");
  });
  bool created = false;
  Sweep s;
  try {
    s = WriteSweep(a.file, a.out, &created);
  } catch (const InputError&) {
    if (!made.empty()) {
      std::error_code ec;
      fs::remove(made.front() / kLockFileName, ec);
      lock.reset();
      for (const auto& d : made) fs::remove(d, ec);
    }
    throw;
  }
  std::printf(
      "sweep %s: %zu points (%s) in %s%s\n", a.file.c_str(), s.points.size(),
      [&] {
        std::string k;
        for (const auto& x : s.keys) k += (k.empty() ? "" : ", ") + x;
        return k;
      }()
          .c_str(),
      a.out.c_str(), created ? "" : " (already expanded: unchanged)");
  std::fflush(stdout);  // before the points' processes write
  const json m = ReadSweepManifest(a.out, true);
  if (a.slurm) return RunSlurm(a, a.out, m);
  if (!a.local) {
    std::printf(
        "run it with --local [-j N] or --slurm [--submit], or point by point: "
        "stylecost run --sweep %s --index I\n",
        a.out.c_str());
    return 0;
  }
  const int failed = RunLocal(a, a.out, m);
  const int rc = RunSweepReportCommand(a.out);
  if (failed > 0) {
    const json after = ReadSweepManifest(a.out, true);
    std::printf("%d point(s) failed:\n", failed);
    for (const auto& p : after["points"])
      if (p["status"] == "failed")
        std::printf("  point %d (%s): %s\n", p["index"].get<int>(),
                    p["name"].get<std::string>().c_str(),
                    p.value("message", std::string("?")).c_str());
    return 1;
  }
  return rc;
}

int RunSweepPointCommand(const SweepPointArgs& a) {
  const json m = ReadSweepManifest(a.dir);
  const int n = static_cast<int>(m["points"].size());
  if (a.index < 0 || a.index >= n)
    throw InputError("--index: expected 0 to " + std::to_string(n - 1) + " (the " +
                     std::to_string(n) + " points of " + a.dir + "), got " +
                     std::to_string(a.index));
  const json& p = m["points"][a.index];
  const std::string name = p["name"];
  // Before the status says "running": a point another process runs is refused untouched.
  const auto lock = DirLock::Acquire(a.dir + "/" + SweepRunDir(p),
                                     "sweep point " + std::to_string(a.index) + " of " + a.dir);
  json extra = json::object();
  for (const char* k : {"SLURM_JOB_ID", "SLURM_ARRAY_JOB_ID", "SLURM_ARRAY_TASK_ID"}) {
    std::string key = k;
    for (char& c : key) c = static_cast<char>(std::tolower(c));
    if (!Env(k).empty()) extra[key] = Env(k);
  }
  std::fprintf(stderr, "sweep %s: point %d (%s)%s\n", a.dir.c_str(), a.index, name.c_str(),
               extra.contains("slurm_array_task_id")
                   ? (" under slurm job " + extra["slurm_array_job_id"].get<std::string>() +
                      " task " + extra["slurm_array_task_id"].get<std::string>())
                         .c_str()
                   : "");
  if (SweepPointComplete(a.dir, p)) {
    std::printf("point %d (%s): complete, skipped\n", a.index, name.c_str());
    return 0;
  }
  const auto t0 = std::chrono::steady_clock::now();
  WriteSweepPointStatus(a.dir, a.index, "running", extra);
  const auto failed = [&](int code, const std::string& what) {
    json e = extra;
    e["message"] = what;
    e["exit_code"] = code;
    e["seconds"] = Since(t0);
    WriteSweepPointStatus(a.dir, a.index, "failed", e);
  };
  try {
    RunArgs ra;
    ra.file = a.dir + "/" + p["file"].get<std::string>();
    const ExperimentConfig c = LoadExperiment(ra.file);
    if (SweepFingerprint(c) != p.value("fingerprint", ""))
      throw InputError(ra.file + ": changed since the sweep was expanded (fingerprint " +
                       SweepFingerprint(c) + ", sweep.json has " +
                       p.value("fingerprint", std::string("?")) + ")");
    ra.options.out = a.dir + "/" + SweepRunDir(p);
    ra.options.jobs = a.jobs;
    if (a.jobs < 0 && !Env("SLURM_CPUS_PER_TASK").empty())
      ra.options.jobs = std::max(1, std::atoi(Env("SLURM_CPUS_PER_TASK").c_str()));
    ra.options.quiet = a.quiet;
    const int rc = RunExperimentCommand(ra);
    json e = extra;
    e["exit_code"] = rc;
    e["seconds"] = Since(t0);
    WriteSweepPointStatus(a.dir, a.index, "complete", e);
    return rc;
  } catch (const RaterError& e) {
    failed(4, e.what());
    throw;
  } catch (const InputError& e) {
    failed(2, e.what());
    throw;
  } catch (const std::exception& e) {
    failed(3, e.what());
    throw;
  }
}

int RunSweepReportCommand(const std::string& dir) {
  const auto lock =
      DirLock::AcquireChecked(dir, "stylecost sweep-report", [&] { ReadSweepManifest(dir); });
  const int complete = AggregateSweep(dir);
  const json m = ReadSweepManifest(dir);
  const int n = static_cast<int>(m["points"].size());
  std::string out;
  const auto files = RunSweepPlots(dir, &out);
  if (!files)
    std::fprintf(stderr, "warning: sweep plots failed (tools/cli/report.py): %s\n", out.c_str());
  std::printf("sweep %s: %d of %d points complete; table %s/sweep_metrics.csv%s\n", dir.c_str(),
              complete, n, dir.c_str(), files ? (", report " + dir + "/sweep.html").c_str() : "");
  return complete == n ? 0 : 1;
}

}  // namespace stylecost
