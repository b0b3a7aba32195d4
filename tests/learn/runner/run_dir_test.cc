// learn/runner/run_dir: a run directory, new, resumed by fingerprint, refused for another
// configuration.
#include "learn/runner/run_dir.h"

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

}  // namespace
}  // namespace stylecost
