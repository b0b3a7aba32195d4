// learn/runner/run_dir: a run directory, new, resumed by fingerprint, refused for another
// configuration.
#include "learn/runner/run_dir.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <thread>

#include "core/dir_lock.h"
#include "core/error.h"
#include "core/file_util.h"
#include "learn/queries.h"
#include "learn/raters.h"
#include "learn/runner/job_pool.h"
#include "tests/test_util.h"

namespace stylecost {
namespace {

namespace fs = std::filesystem;

TEST_CASE("Run directory: new, resumed by fingerprint, refused for another configuration") {
  const fs::path d = test::TempDir("stylecost_run_dir");
  bool resumed = true;
  RunDir r = RunDir::Open((d / "run").string(), "fp1", false, &resumed);
  CHECK_FALSE(resumed);
  r.Write("sub/a.txt", "hello");
  CHECK(ReadFile(r.Path("sub/a.txt")) == "hello");
  CHECK(r.files().count("sub/a.txt") == 1);
  // Not a run (no manifest): refused, also with --fresh.
  CHECK_THROWS_WITH(RunDir::Open((d / "run").string(), "fp1", false, &resumed),
                    Catch::Contains("holds no stylecost run"));
  CHECK_THROWS_WITH(RunDir::Open((d / "run").string(), "fp1", true, &resumed),
                    Catch::Contains("refusing to delete it with --fresh"));
  WriteFileAtomic(r.Path("manifest.json"),
                  R"({"fingerprint": "fp1", "experiment_file": "x.yaml"})");
  RunDir again = RunDir::Open((d / "run").string(), "fp1", false, &resumed);
  CHECK(resumed);
  CHECK_THROWS_WITH(RunDir::Open((d / "run").string(), "fp2", false, &resumed),
                    Catch::Contains("holds a run of a different configuration (x.yaml)"));
  RunDir fresh = RunDir::Open((d / "run").string(), "fp2", true, &resumed);
  CHECK_FALSE(resumed);
  CHECK_FALSE(fs::exists(fresh.Path("sub/a.txt")));
}

TEST_CASE("Directory lock: another process or thread is refused, a killed holder leaves none") {
  const fs::path d = test::TempDir("stylecost_dir_lock");
  const std::string dir = (d / "run").string();
  int ready[2];
  REQUIRE(pipe(ready) == 0);
  const pid_t child = fork();
  if (child == 0) {
    const auto lock = DirLock::Acquire(dir, "a test holder");
    if (write(ready[1], "x", 1) != 1) _exit(1);
    pause();
    _exit(0);
  }
  char c;
  REQUIRE(read(ready[0], &c, 1) == 1);
  CHECK_THROWS_WITH(DirLock::Acquire(dir, "test"),
                    Catch::Contains(dir + ": in use by process " + std::to_string(child)) &&
                        Catch::Contains("a test holder"));
  bool resumed = false;
  CHECK_THROWS_WITH(RunDir::Open(dir, "fp", true, &resumed), Catch::Contains("in use by process"));
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  // The kernel dropped the killed holder's lock: no stale lock blocks the next run.
  auto lock = DirLock::Acquire(dir, "test");
  CHECK(DirLock::Acquire(dir, "again") == lock);  // the same thread shares it
  std::string other;
  std::thread t([&] {
    try {
      DirLock::Acquire(dir, "thread");
    } catch (const InputError& e) {
      other = e.what();
    }
  });
  t.join();
  CHECK_THAT(other, Catch::Contains("in use by another thread of this process"));
  CHECK(EmptyButLock(dir));
  lock.reset();
  RunDir r = RunDir::Open(dir, "fp", false, &resumed);  // a directory with only the lock is new
  CHECK_FALSE(resumed);
}

// A holder that has ended while a process it forked still shares the lock's file (the labeling
// server, a job worker: they die with it a few ms later).
static pid_t HolderWithLingeringChild(const std::string& dir, int linger_ms) {
  int ready[2];
  REQUIRE(pipe(ready) == 0);
  const pid_t holder = fork();
  if (holder == 0) {
    const auto lock = DirLock::Acquire(dir, "a test holder");
    if (fork() == 0) {
      close(1);  // (a test runner reading the output would wait for it)
      close(2);
      usleep(linger_ms * 1000);
      _exit(0);
    }
    if (write(ready[1], "x", 1) != 1) _exit(1);
    _exit(0);
  }
  char c;
  REQUIRE(read(ready[0], &c, 1) == 1);
  waitpid(holder, nullptr, 0);
  close(ready[0]);
  close(ready[1]);
  return holder;
}

TEST_CASE("Directory lock: an ended holder's forked children are waited for, up to 2 s") {
  const fs::path d = test::TempDir("stylecost_dir_lock_children");
  const std::string dir = (d / "run").string();
  HolderWithLingeringChild(dir, 300);
  CHECK_NOTHROW(DirLock::Acquire(dir, "the next run"));  // after the child's ~300 ms
  const std::string dir2 = (d / "run2").string();
  const pid_t holder = HolderWithLingeringChild(dir2, 3000);
  CHECK_THROWS_WITH(DirLock::Acquire(dir2, "the next run"),
                    Catch::Contains("in use by process " + std::to_string(holder)) &&
                        Catch::Contains("which has ended; a process it started still holds"));
}

TEST_CASE("Directory lock: AcquireChecked checks before and after taking the lock") {
  const fs::path d = test::TempDir("stylecost_dir_lock_checked");
  const std::string dir = (d / "other").string();
  int calls = 0;
  const auto lock = DirLock::AcquireChecked(dir, "test", [&] { ++calls; });
  CHECK(calls == 2);
  CHECK(lock != nullptr);
  // A check that refuses the directory: no lock is taken, no lock file made.
  const std::string refused = (d / "refused").string();
  fs::create_directories(refused);
  calls = 0;
  CHECK_THROWS_WITH(DirLock::AcquireChecked(refused, "test",
                                            [&] {
                                              ++calls;
                                              throw InputError(refused + ": not ours");
                                            }),
                    Catch::Contains("not ours"));
  CHECK(calls == 1);
  CHECK(fs::is_empty(refused));
}

}  // namespace
}  // namespace stylecost
