// The runner's parts on their own: the job pool, the run directory, the query pairing.
#include <signal.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/file_util.h"
#include "learn/queries.h"
#include "learn/raters.h"
#include "learn/runner/job_pool.h"
#include "learn/runner/run_dir.h"
#include "tests/test_util.h"

namespace stylecost {
namespace {

namespace fs = std::filesystem;

TEST_CASE("Query pairs: (x0, x'1), (x'1, x'2), (x0, x'3), (x'3, x'4), ...") {
  const auto p = QueryPairs(5);
  REQUIRE(p.size() == 5);
  const std::vector<std::pair<int, int>> want{{0, 1}, {1, 2}, {0, 3}, {3, 4}, {0, 5}};
  CHECK(p == want);
  CHECK(QueryPairs(0).empty());
}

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

}  // namespace
}  // namespace stylecost
