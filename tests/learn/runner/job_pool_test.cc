// learn/runner/job_pool: jobs in their own processes, typed failures, the watched process.
#include "learn/runner/job_pool.h"

#include <signal.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <map>

#include "core/error.h"
#include "core/file_util.h"
#include "learn/queries.h"
#include "learn/raters.h"
#include "learn/runner/run_dir.h"
#include "tests/test_util.h"

namespace stylecost {
namespace {

namespace fs = std::filesystem;

TEST_CASE("Job pool: every job runs in its own process, and the first failure comes back typed") {
  const fs::path d = test::TempDir("stylecost_job_pool");
  std::vector<PoolJob> jobs;
  for (int i = 0; i < 5; ++i) jobs.push_back({"j" + std::to_string(i), "job " + std::to_string(i)});
  JobPoolOptions o;
  o.parallel = 2;
  o.error_file = [&](const std::string& k) { return (d / (k + ".error")).string(); };
  int started = 0;
  o.on_start = [&](const PoolJob&, pid_t) { ++started; };
  const pid_t parent = getpid();
  RunJobPool(
      jobs,
      [&](size_t i) {
        CHECK(getpid() != parent);  // a child: its state dies with it
        WriteFileAtomic((d / ("out" + std::to_string(i))).string(), std::to_string(i));
      },
      o);
  CHECK(started == 5);
  for (int i = 0; i < 5; ++i)
    CHECK(ReadFile((d / ("out" + std::to_string(i))).string()) == std::to_string(i));
  // A job's InputError and RaterError come back as such, with the job's label and message.
  CHECK_THROWS_MATCHES(RunJobPool(
                           jobs,
                           [](size_t i) {
                             if (i == 3) throw InputError("styles[1].labels: bad");
                           },
                           o),
                       InputError, Catch::Matchers::Message("job 3: styles[1].labels: bad"));
  CHECK_THROWS_AS(RunJobPool(
                      jobs,
                      [](size_t i) {
                        if (i == 0) throw RaterError("no answer");
                      },
                      o),
                  RaterError);
  // A job that dies without a message.
  CHECK_THROWS_WITH(RunJobPool(
                        {{"k", "crash"}}, [](size_t) { raise(SIGKILL); }, o),
                    Catch::Contains("crash: the job's process died (status 137)"));
}

TEST_CASE("Job pool: the watched process ending stops the jobs at once") {
  const pid_t watched = fork();
  if (watched == 0) _exit(0);  // ends right away, like a labeling server that crashed
  JobPoolOptions o;
  o.watched = watched;
  bool told = false;
  o.on_watched_exit = [&] { told = true; };
  CHECK_THROWS_WITH(RunJobPool(
                        {{"a", "a"}}, [](size_t) { sleep(30); }, o),
                    Catch::Contains("the labeling server stopped"));
  CHECK(told);
}

TEST_CASE("Job pool: keep_going runs every job and reports each exit code") {
  std::vector<PoolJob> jobs{{"a", "a"}, {"b", "b"}, {"c", "c"}};
  std::map<std::string, int> codes;
  JobPoolOptions o;
  o.parallel = 2;
  o.keep_going = true;
  o.on_exit = [&](const PoolJob& j, int code) { codes[j.key] = code; };
  RunJobPool(
      jobs,
      [](size_t i) {
        if (i == 0) throw InputError("bad input");
        if (i == 1) _exit(7);
      },
      o);
  CHECK(codes == std::map<std::string, int>{{"a", 2}, {"b", 7}, {"c", 0}});
}

}  // namespace
}  // namespace stylecost
