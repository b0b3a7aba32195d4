// A run's output directory: opening (new, resumed or --fresh), paths, atomic writes, the list of
// files written (for the manifest), and the progress lines a run prints.
#pragma once

#include <chrono>
#include <memory>
#include <set>
#include <string>

namespace stylecost {

class DirLock;

// Progress lines "[12.3 s] ..." on stderr, one write per line (lines of parallel jobs do not
// interleave); nothing when quiet.
class Progress {
 public:
  explicit Progress(bool quiet) : quiet_(quiet), t0_(std::chrono::steady_clock::now()) {}
  void operator()(const char* fmt, ...) const __attribute__((format(printf, 2, 3)));
  double Elapsed() const;  // s since construction

 private:
  bool quiet_;
  std::chrono::steady_clock::time_point t0_;
};

// Seconds since t0.
double Since(std::chrono::steady_clock::time_point t0);

class RunDir {
 public:
  // Opens `dir` for a run whose configuration has `fingerprint` and holds it (DirLock) while
  // this RunDir (or a copy) lives. An empty or missing dir starts a new run; a dir with a run of
  // the same fingerprint is resumed (*resumed = true); fresh deletes an earlier run first (under
  // the lock). Throws InputError for a dir that holds something else, a run of another
  // configuration, or a run another process is writing ("DIR: in use by process N ...").
  static RunDir Open(const std::string& dir, const std::string& fingerprint, bool fresh,
                     bool* resumed);

  const std::string& dir() const { return dir_; }
  std::string Path(const std::string& rel) const { return dir_ + "/" + rel; }
  // Writes rel atomically (temporary file, then rename), creating its folder; records it.
  void Write(const std::string& rel, const std::string& content);
  void Wrote(const std::string& rel) { files_.insert(rel); }  // records a file written elsewhere
  void MakeDir(const std::string& rel) const;                 // creates dir/rel
  const std::set<std::string>& files() const { return files_; }
  const std::shared_ptr<DirLock>& lock() const { return lock_; }

 private:
  explicit RunDir(std::string dir) : dir_(std::move(dir)) {}
  std::string dir_;
  std::shared_ptr<DirLock> lock_;
  std::set<std::string> files_;
};

}  // namespace stylecost
