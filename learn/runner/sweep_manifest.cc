// A sweep directory's state: sweep.json (validated) with each point's status from
// DIR/status/NNNN.json and its run directory (declared in sweep.h).
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>

#include "core/error.h"
#include "core/file_util.h"
#include "core/names.h"
#include "learn/runner/manifest.h"
#include "learn/runner/sweep.h"

namespace stylecost {

using nlohmann::json;

namespace {

std::string StatusFile(const std::string& dir, int index) {
  char b[32];
  std::snprintf(b, sizeof b, "/status/%04d.json", index);
  return dir + b;
}

std::string HostName() {
  char h[256] = {0};
  if (gethostname(h, sizeof h - 1) != 0) return "?";
  return h;
}

}  // namespace

void WriteSweepPointStatus(const std::string& dir, int index, const std::string& status,
                           json extra) {
  MakeDirectories(dir + "/status");
  extra["status"] = status;
  extra["index"] = index;
  extra["host"] = HostName();
  extra["pid"] = static_cast<long>(getpid());
  extra["time"] = Iso8601Now();
  WriteFileAtomic(StatusFile(dir, index), extra.dump(1) + "\n");
}

bool SweepPointComplete(const std::string& dir, const json& point) {
  const std::string sf = StatusFile(dir, point.at("index").get<int>());
  const std::string rm = dir + "/" + SweepRunDir(point) + "/manifest.json";
  if (!PathExists(sf) || !PathExists(rm)) return false;
  try {
    const json st = ReadJsonFile(sf);
    const json m = ReadJsonFile(rm);
    return JsonTextOr(st, "status", "") == "complete" &&
           JsonTextOr(m, "status", "") == "complete" &&
           FingerprintDigest(JsonTextOr(m, "fingerprint", "")) == point.value("fingerprint", "");
  } catch (const InputError&) {
    return false;
  }
}

json ReadSweepManifest(const std::string& dir, bool write) {
  const std::string path = dir + "/sweep.json";
  if (!PathExists(path))
    throw InputError(
        dir + ": holds no sweep (sweep.json); expand one with stylecost sweep FILE -o " + dir);
  json m = ReadJsonFile(path, "the sweep's manifest");
  const auto bad = [&](const std::string& field, const std::string& what) {
    return InputError(path + ": " + field + ": " + what +
                      " (the sweep's manifest was edited or damaged; expand the sweep again "
                      "into a new directory)");
  };
  if (!m.is_object() || !m.contains("format") || m["format"] != "stylecost.sweep")
    throw bad("format", "expected \"stylecost.sweep\"");
  if (!m.contains("points") || !m["points"].is_array())
    throw bad("points", "expected a list of points");
  for (size_t i = 0; i < m["points"].size(); ++i) {
    const json& p = m["points"][i];
    const std::string at = "points[" + std::to_string(i) + "]";
    if (!p.is_object()) throw bad(at, "expected an object");
    if (!p.contains("index") || !p["index"].is_number_integer() || p["index"] != i)
      throw bad(at + ".index", "expected " + std::to_string(i) + " (points are numbered in order)");
    for (const char* k : {"name", "fingerprint", "run_dir", "file"})
      if (!p.contains(k) || !p[k].is_string()) throw bad(at + "." + k, "expected text");
    const std::string name = p["name"].get<std::string>();
    if (const std::string e = NameError(name, NameKind::kDirectory, kMaxPointNameLength);
        !e.empty())
      throw bad(at + ".name", e);
    // Where the point's files are: inside this directory, nowhere else.
    if (p["run_dir"] != "runs/" + name)
      throw bad(at + ".run_dir", "expected \"runs/" + name + "\"");
    if (p["file"] != SweepPointFile(static_cast<int>(i)))
      throw bad(at + ".file", "expected \"" + SweepPointFile(static_cast<int>(i)) + "\"");
  }
  const std::string host = HostName();
  for (json& p : m["points"]) {
    const int index = p.at("index").get<int>();
    const std::string sf = StatusFile(dir, index);
    json st = json::object();
    if (PathExists(sf)) {
      try {
        st = ReadJsonFile(sf);
      } catch (const InputError&) {
      }
    }
    std::string status = JsonTextOr(st, "status", "pending");
    if (status == "complete" && !SweepPointComplete(dir, p)) status = "pending";
    if (status == "running" && JsonTextOr(st, "host", "") == host) {
      const long pid = static_cast<long>(JsonIntOr(st, "pid"));
      if (pid <= 0 || (kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH))
        status = "interrupted";
    }
    p["status"] = status;
    p.erase("message");
    for (const char* k : {"message", "exit_code", "seconds", "slurm_job_id", "slurm_array_job_id",
                          "slurm_array_task_id", "host"})
      if (st.contains(k)) p[k] = st[k];
  }
  if (write) WriteFileAtomic(path, m.dump(1) + "\n");
  return m;
}

}  // namespace stylecost
