// One writer per output directory. A process that writes into a run or sweep directory holds an
// flock(2) on DIR/.stylecost.lock for as long as it writes; the kernel drops it when the process
// ends, however it ends, so a killed run leaves no stale lock and its resume is not blocked. The
// file stays (removing a lock file races with the next taker); it holds the holder's pid and
// host for the message the next taker gets. Works on local file systems and NFS v4 (Linux maps
// flock to byte-range locks there).
#pragma once

#include <functional>
#include <memory>
#include <string>

namespace stylecost {

constexpr char kLockFileName[] = ".stylecost.lock";

class DirLock {
 public:
  // Takes `dir` (creating it) for `what` ("stylecost run"). Within one thread a second
  // Acquire of the same directory shares the lock. Throws InputError "DIR: in use by process
  // N on HOST (WHAT since TIME); wait for it to end or give another directory" when another
  // process or thread holds it, or naming the reason when the directory cannot be made.
  static std::shared_ptr<DirLock> Acquire(const std::string& dir, const std::string& what);
  // Acquire between two calls of `check` (which throws InputError for a directory that is not
  // what the command expects): before, so that a directory of something else gets no lock
  // file; after, since another process may have changed it until the lock was held.
  static std::shared_ptr<DirLock> AcquireChecked(const std::string& dir, const std::string& what,
                                                 const std::function<void()>& check);
  ~DirLock();
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;
  const std::string& dir() const { return dir_; }

 private:
  DirLock(std::string dir, int fd) : dir_(std::move(dir)), fd_(fd) {}
  std::string dir_;  // canonical
  int fd_;
};

// True for the directory's own lock file (not a result: manifests, emptiness checks and
// --fresh leave it out).
bool IsLockFile(const std::string& file_name);
// True for a directory that holds nothing but (perhaps) its lock file and, when given, an entry
// named `also` (a sweep's points.partial/); throws InputError when it cannot be listed.
bool EmptyButLock(const std::string& dir, const std::string& also = "");

}  // namespace stylecost
