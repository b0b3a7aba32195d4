// Sweeps: expansion of a sweep file (grid x list, dotted paths into lists), its errors with
// FILE:LINE, the manifest, and a local sweep whose bad point fails alone.
#include "learn/runner/sweep.h"

#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "core/error.h"
#include "core/file_util.h"
#include "tests/test_util.h"

using namespace stylecost;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string kData = std::string(STYLECOST_TEST_DATA) + "/sweep";

fs::path TempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("stylecost_sweep_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A sweep file in a temporary folder whose base is tests/data/sweep/tiny.yaml.
std::string SweepFile(const fs::path& dir, const std::string& body) {
  const std::string path = (dir / "s.yaml").string();
  std::ofstream(path) << "base: " << kData << "/tiny.yaml\n" << body;
  return path;
}

std::string ErrorOf(const std::string& path) {
  try {
    LoadSweep(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

using Run = test::ShRun;
using test::Sh;

}  // namespace

TEST_CASE("A sweep expands grid x list in order, with overrides into lists") {
  const fs::path d = TempDir("expand");
  const std::string f = SweepFile(d,
                                  "name_pattern: \"p{index}-s{seed}-{queries.strategy}\"\n"
                                  "grid:\n"
                                  "  seed: [1, 2, 3]\n"
                                  "  queries.strategy: [random, information_gain]\n"
                                  "list:\n"
                                  "  - {lambda: 0.5}\n"
                                  "  - styles[0].labels: 12\n"
                                  "    styles[0].rater.beta: 3\n");
  const Sweep s = LoadSweep(f);
  REQUIRE(s.points.size() == 12);  // 2 list entries x 3 seeds x 2 strategies
  REQUIRE(s.keys == std::vector<std::string>{"seed", "queries.strategy", "lambda",
                                             "styles[0].labels", "styles[0].rater.beta"});
  // The first grid key varies slowest, the list outermost.
  CHECK(s.points[0].config.seed == 1);
  CHECK(s.points[0].config.StrategyOf("featurized") == "random");
  CHECK(s.points[1].config.StrategyOf("featurized") == "information_gain");
  CHECK(s.points[2].config.seed == 2);
  CHECK(s.points[0].config.train.lambda == 0.5);
  CHECK(s.points[0].config.styles[0].labels == 8);  // the base's
  CHECK(s.points[6].config.train.lambda == 1.0);
  CHECK(s.points[6].config.styles[0].labels == 12);
  CHECK(s.points[6].config.styles[0].rater.beta == 3.0);
  CHECK(s.points[5].name == "p0005-s3-information_gain");
  CHECK(s.points[5].config.name == s.points[5].name);
  CHECK(s.points[6].overrides == json({{"seed", 1},
                                       {"queries.strategy", "random"},
                                       {"styles[0].labels", 12},
                                       {"styles[0].rater.beta", 3}}));
  // Every point is a different configuration.
  std::set<std::string> prints;
  for (const auto& p : s.points) prints.insert(Fingerprint(p.config));
  CHECK(prints.size() == 12);
}

TEST_CASE("Sweep file errors name the sweep file, its line and the key") {
  const fs::path d = TempDir("errors");
  const auto check = [&](const std::string& body, const std::string& expect) {
    const std::string f = SweepFile(d, body);
    const std::string e = ErrorOf(f);
    INFO(body << "\n-> " << e);
    CHECK(e.rfind(f + ":", 0) == 0);
    CHECK(e.find(expect) != std::string::npos);
  };
  check("grid:\n  queries.strat: [random]\n", ":3: queries.strat: unknown key");
  check("grid:\n  seed: [1, abc]\n", ":3: seed: expected an integer");
  check("grid:\n  seed: [1]\n  styles[3].labels: [4]\n", ":4: styles[3].labels: ");
  check("grid:\n  seed: [1]\n  styles[0].labels: [4, -1]\n",
        ":4: styles[0].labels: expected an integer in [1, 100000], got -1");
  check("grid:\n  seed: 3\n", ":3: grid.seed: expected a non-empty list");
  check("grid:\n  foo..bar: [1]\n", ":3: foo..bar: expected a dotted key path");
  check("grid:\n  lambda: [1, 2]\nname_pattern: x\n", ":4: name_pattern: points 0 and 1");
  check("grid:\n  lambda: [1, 2]\nname_pattern: \"{nope}\"\n", "name_pattern: {nope}");
  check("grid:\n  seed: [1]\nlist:\n  - {seed: 2}\n", ":5: list[0].seed: also swept in grid");
  check("bse: 1\n", ":2: sweep.bse: unknown key");
  check("", "expected grid, list or both");
  // A check across keys is said at the point, with the base file's message.
  check("list:\n  - {queries.neural_strategy: disagreement, costs: [neural, ssd]}\n",
        ":3: point 0 (queries.neural_strategy=disagreement, costs=[neural, ssd]): ");
}

TEST_CASE("A sweep directory: points reload with their fingerprints, re-expanding is a no-op") {
  const fs::path d = TempDir("manifest");
  const std::string dir = (d / "sweep").string();
  const Sweep s = LoadSweep(kData + "/tiny_sweep.yaml");
  bool created = false;
  WriteSweep(s, dir, &created);
  REQUIRE(created);
  const json m = ReadSweepManifest(dir);
  REQUIRE(m["points"].size() == 4);
  CHECK(m["git_commit"].get<std::string>().size() == 40);
  for (const auto& p : m["points"]) {
    const ExperimentConfig c = LoadExperiment(dir + "/" + p["file"].get<std::string>());
    CHECK(SweepFingerprint(c) == p["fingerprint"]);
    CHECK(p["status"] == "pending");
  }
  const std::string before = ReadFile(dir + "/sweep.json");
  WriteSweep(s, dir, &created);
  CHECK_FALSE(created);
  CHECK(ReadFile(dir + "/sweep.json") == before);
  // Another sweep into the same directory is refused.
  const Sweep other = LoadSweep(kData + "/bad_point_sweep.yaml");
  CHECK_THROWS_WITH(WriteSweep(other, dir, &created), Catch::Contains("holds another sweep"));
  // Status files decide the status; a dead running point is interrupted.
  WriteSweepPointStatus(dir, 2, "running", {{"pid", 999999999}});
  json st = ReadJsonFile(dir + "/status/0002.json");
  st["pid"] = 999999999;  // no such process
  WriteFileAtomic(dir + "/status/0002.json", st.dump());
  CHECK(ReadSweepManifest(dir)["points"][2]["status"] == "interrupted");
  WriteSweepPointStatus(dir, 1, "complete");  // but its run directory holds no complete run
  CHECK(ReadSweepManifest(dir)["points"][1]["status"] == "pending");
}

TEST_CASE("stylecost sweep --local runs every point, and a bad point fails alone") {
  const fs::path d = TempDir("local");
  const std::string dir = (d / "bad").string();
  const Run r = Sh("sweep " + kData + "/bad_point_sweep.yaml -o " + dir + " --local -j 2 -q");
  INFO(r.out);
  CHECK(r.code == 1);
  CHECK(r.out.find("point 1 (tiny-0001): happy/featurized: external rater 'exit 5'") !=
        std::string::npos);
  const json m = ReadSweepManifest(dir);
  CHECK(m["points"][0]["status"] == "complete");
  CHECK(m["points"][1]["status"] == "failed");
  CHECK(m["points"][1]["exit_code"] == 4);
  CHECK(m["points"][2]["status"] == "complete");
  CHECK(m["points"][3]["status"] == "complete");
  const std::string csv = ReadFile(dir + "/sweep_metrics.csv");
  CHECK(csv.find("1,tiny-0001,failed,2,external,exit 5") != std::string::npos);
  CHECK(csv.find("happy.featurized.heldout_accuracy") != std::string::npos);
  CHECK(fs::exists(dir + "/sweep.html"));
  CHECK(fs::exists(dir + "/plots/sweep_learning.png"));

  // One point run by index equals the local pool's run of it, byte for byte.
  const std::string dir2 = (d / "again").string();
  REQUIRE(Sh("sweep " + kData + "/bad_point_sweep.yaml -o " + dir2).code == 0);
  const Run one = Sh("run --sweep " + dir2 + " --index 2 --jobs 2 -q");
  INFO(one.out);
  REQUIRE(one.code == 0);
  CHECK(ReadFile(dir2 + "/runs/tiny-0002/metrics.json") ==
        ReadFile(dir + "/runs/tiny-0002/metrics.json"));
  const Run skip = Sh("run --sweep " + dir2 + " --index 2");
  CHECK(skip.out.find("complete, skipped") != std::string::npos);
  const Run bad = Sh("run --sweep " + dir2 + " --index 4");
  CHECK(bad.code == 2);
  CHECK(bad.out.find("--index: expected 0 to 3") != std::string::npos);
}
