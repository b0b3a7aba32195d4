#include "learn/runner/run_dir.h"

#include <unistd.h>

#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/file_util.h"

namespace stylecost {

namespace fs = std::filesystem;

double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double Progress::Elapsed() const { return Since(t0_); }

void Progress::operator()(const char* fmt, ...) const {
  if (quiet_) return;
  char buf[1024];
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  char t[40];
  std::snprintf(t, sizeof t, "%.6g", Elapsed());
  const std::string line = std::string("[") + t + " s] " + buf + "\n";
  if (::write(2, line.data(), line.size()) < 0) return;
}

RunDir RunDir::Open(const std::string& dir, const std::string& fingerprint, bool fresh,
                    bool* resumed) {
  *resumed = false;
  const std::string manifest = dir + "/manifest.json";
  if (PathExists(dir) && !fs::is_empty(dir)) {
    if (fresh) {
      if (!PathExists(manifest))
        throw InputError(dir +
                         ": not empty and holds no stylecost run (manifest.json); refusing "
                         "to delete it with --fresh");
      fs::remove_all(dir);
    } else {
      if (!PathExists(manifest))
        throw InputError(dir +
                         ": not empty and holds no stylecost run (manifest.json); give "
                         "another --out");
      const nlohmann::json m = ReadJsonFile(manifest, "the run's manifest");
      if (m.value("fingerprint", "") != fingerprint)
        throw InputError(dir + ": holds a run of a different configuration (" +
                         m.value("experiment_file", std::string("?")) +
                         "); give --fresh to replace it or another --out");
      *resumed = true;
    }
  }
  fs::create_directories(dir);
  return RunDir(dir);
}

void RunDir::Write(const std::string& rel, const std::string& content) {
  fs::create_directories(fs::path(Path(rel)).parent_path());
  WriteFileAtomic(Path(rel), content);
  Wrote(rel);
}

void RunDir::MakeDir(const std::string& rel) const { fs::create_directories(Path(rel)); }

}  // namespace stylecost
