#include "learn/runner/run_dir.h"

#include <unistd.h>

#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/dir_lock.h"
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
  const auto check_is_run = [&](const char* advice) {
    if (IsDirectory(dir) && !EmptyButLock(dir) && !PathExists(manifest))
      throw InputError(dir + ": not empty and holds no stylecost run (manifest.json); " + advice);
  };
  if (PathExists(dir) && !IsDirectory(dir))
    throw InputError(dir + ": is a file; expected a run directory (give another --out)");
  RunDir run(dir);
  run.lock_ = DirLock::AcquireChecked(dir, "a stylecost run", [&] {
    check_is_run(fresh ? "refusing to delete it with --fresh" : "give another --out");
  });
  if (!EmptyButLock(dir)) {
    if (fresh) {
      // Everything but the lock this process holds.
      std::error_code ec;
      for (fs::directory_iterator it(dir, ec), e; !ec && it != e; it.increment(ec)) {
        if (IsLockFile(it->path().filename().string())) continue;
        std::error_code rm;
        fs::remove_all(it->path(), rm);
        if (rm)
          throw InputError(it->path().string() + ": cannot delete it for --fresh: " + rm.message());
      }
      if (ec) throw InputError(dir + ": cannot list the directory: " + ec.message());
    } else {
      const nlohmann::json m = ReadJsonFile(manifest, "the run's manifest");
      const auto text = [&](const char* key) { return JsonTextOr(m, key); };
      if (!m.is_object())
        throw InputError(manifest +
                         ": expected a JSON object (the run's manifest); give --fresh "
                         "to start the run again or another --out");
      if (text("fingerprint").empty())
        throw InputError(manifest +
                         ": fingerprint: expected text (the manifest was edited or "
                         "damaged); give --fresh to start the run again or another --out");
      if (text("fingerprint") != fingerprint)
        throw InputError(dir + ": holds a run of a different configuration (" +
                         (text("experiment_file").empty() ? "?" : text("experiment_file")) +
                         "); give --fresh to replace it or another --out");
      *resumed = true;
    }
  }
  return run;
}

void RunDir::Write(const std::string& rel, const std::string& content) {
  MakeDirectories(fs::path(Path(rel)).parent_path());
  WriteFileAtomic(Path(rel), content);
  Wrote(rel);
}

void RunDir::MakeDir(const std::string& rel) const { MakeDirectories(Path(rel)); }

}  // namespace stylecost
