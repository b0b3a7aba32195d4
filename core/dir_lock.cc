#include "core/dir_lock.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <map>
#include <mutex>
#include <thread>

#include "core/error.h"

namespace stylecost {
namespace {

namespace fs = std::filesystem;

struct Held {
  std::weak_ptr<DirLock> lock;
  std::thread::id owner;
};
std::mutex& RegistryMutex() {
  static std::mutex m;
  return m;
}
std::map<std::string, Held>& Registry() {
  static std::map<std::string, Held> r;
  return r;
}

std::string HolderText(int fd) {
  char buf[512] = {0};
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  std::string s = n > 0 ? std::string(buf, static_cast<size_t>(n)) : "";
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s;
}

// The pid a holder's text names ("process N on HOST (...)") when HOST is this machine; else 0.
pid_t LocalHolder(const std::string& text) {
  char host[256] = "?";
  ::gethostname(host, sizeof host - 1);
  long pid = 0;
  char name[256] = "";
  if (std::sscanf(text.c_str(), "process %ld on %255s", &pid, name) != 2) return 0;
  return std::string(name) == host ? static_cast<pid_t>(pid) : 0;
}

// flock(LOCK_EX | LOCK_NB), but a holder that has ended is waited for up to 2 s: its forked
// children (the labeling server, job workers) share the lock's file and die with it
// (PR_SET_PDEATHSIG), a few ms after the parent's exit was reported. False with errno set.
bool TakeLock(int fd) {
  for (int waited_ms = 0;; waited_ms += 20) {
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return true;
    const int err = errno;
    const pid_t holder = err == EWOULDBLOCK ? LocalHolder(HolderText(fd)) : 0;
    if (holder <= 0 || ::kill(holder, 0) == 0 || errno != ESRCH || waited_ms >= 2000) {
      errno = err;
      return false;
    }
    ::usleep(20000);
  }
}

}  // namespace

bool IsLockFile(const std::string& file_name) { return file_name == kLockFileName; }

bool EmptyButLock(const std::string& dir, const std::string& also) {
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), e; !ec && it != e; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (!IsLockFile(name) && (also.empty() || name != also)) return false;
  }
  if (ec) throw InputError(dir + ": cannot list the directory: " + ec.message());
  return true;
}

std::shared_ptr<DirLock> DirLock::AcquireChecked(const std::string& dir, const std::string& what,
                                                 const std::function<void()>& check) {
  check();
  auto lock = Acquire(dir, what);
  check();
  return lock;
}

std::shared_ptr<DirLock> DirLock::Acquire(const std::string& dir, const std::string& what) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir + ": cannot create the directory: " + ec.message());
  const fs::path canon = fs::weakly_canonical(dir, ec);
  const std::string key = ec ? fs::absolute(dir).lexically_normal().string() : canon.string();
  std::lock_guard<std::mutex> guard(RegistryMutex());
  auto it = Registry().find(key);
  if (it != Registry().end()) {
    if (auto held = it->second.lock.lock()) {
      if (it->second.owner == std::this_thread::get_id()) return held;
      throw InputError(dir + ": in use by another thread of this process (" + what +
                       "); wait for it to end or give another directory");
    }
  }
  const std::string file = key + "/" + kLockFileName;
  const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0)
    throw InputError(dir + ": cannot create the lock file " + kLockFileName + ": " +
                     std::strerror(errno));
  if (!TakeLock(fd)) {
    const int err = errno;
    const std::string holder = HolderText(fd);
    ::close(fd);
    if (err != EWOULDBLOCK)
      throw InputError(dir + ": cannot lock " + kLockFileName + ": " + std::strerror(err));
    const pid_t pid = LocalHolder(holder);
    const bool ended = pid > 0 && ::kill(pid, 0) != 0 && errno == ESRCH;
    throw InputError(dir + ": in use by " + (holder.empty() ? "another process" : holder) +
                     (ended ? ", which has ended; a process it started still holds the lock" : "") +
                     "; wait for it to end or give another directory");
  }
  char host[256] = "?";
  ::gethostname(host, sizeof host - 1);
  char when[32] = "";
  const std::time_t now = std::time(nullptr);
  std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  const std::string text = "process " + std::to_string(::getpid()) + " on " + host + " (" + what +
                           " since " + when + ")\n";
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, text.data(), text.size(), 0) < 0) {
    // The lock holds without the text; the next taker's message is only less specific.
  }
  std::shared_ptr<DirLock> lock(new DirLock(key, fd));
  Registry()[key] = {lock, std::this_thread::get_id()};
  return lock;
}

DirLock::~DirLock() {
  std::lock_guard<std::mutex> guard(RegistryMutex());
  auto it = Registry().find(dir_);
  if (it != Registry().end() && it->second.lock.expired()) Registry().erase(it);
  ::close(fd_);  // releases the flock
}

}  // namespace stylecost
