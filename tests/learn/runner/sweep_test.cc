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
  std::vector<ExperimentConfig> configs;  // each point's experiment, as the expansion visits it
  const Sweep s = LoadSweep(f, [&](const SweepPoint& p, const ExperimentConfig& c) {
    CHECK(p.index == static_cast<int>(configs.size()));
    CHECK(p.fingerprint == SweepFingerprint(c));
    configs.push_back(c);
  });
  REQUIRE(s.points.size() == 12);
  REQUIRE(configs.size() == 12);  // 2 list entries x 3 seeds x 2 strategies
  REQUIRE(s.keys == std::vector<std::string>{"seed", "queries.strategy", "lambda",
                                             "styles[0].labels", "styles[0].rater.beta"});
  // The first grid key varies slowest, the list outermost.
  CHECK(configs[0].seed == 1);
  CHECK(configs[0].StrategyOf("featurized") == "random");
  CHECK(configs[1].StrategyOf("featurized") == "information_gain");
  CHECK(configs[2].seed == 2);
  CHECK(configs[0].train.lambda == 0.5);
  CHECK(configs[0].styles[0].labels == 8);  // the base's
  CHECK(configs[6].train.lambda == 1.0);
  CHECK(configs[6].styles[0].labels == 12);
  CHECK(configs[6].styles[0].rater.beta == 3.0);
  CHECK(s.points[5].name == "p0005-s3-information_gain");
  CHECK(configs[5].name == s.points[5].name);
  CHECK(s.points[6].overrides == json({{"seed", 1},
                                       {"queries.strategy", "random"},
                                       {"styles[0].labels", 12},
                                       {"styles[0].rater.beta", 3}}));
  // Every point is a different configuration.
  std::set<std::string> prints;
  for (const auto& c : configs) prints.insert(Fingerprint(c));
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
  bool created = false;
  const Sweep s = WriteSweep(kData + "/tiny_sweep.yaml", dir, &created);
  REQUIRE(created);
  CHECK(s.points.size() == 4);
  const json m = ReadSweepManifest(dir);
  REQUIRE(m["points"].size() == 4);
  CHECK(m["git_commit"].get<std::string>().size() == 40);
  for (const auto& p : m["points"]) {
    const ExperimentConfig c = LoadExperiment(dir + "/" + p["file"].get<std::string>());
    CHECK(SweepFingerprint(c) == p["fingerprint"]);
    CHECK(p["status"] == "pending");
  }
  const std::string before = ReadFile(dir + "/sweep.json");
  WriteSweep(kData + "/tiny_sweep.yaml", dir, &created);
  CHECK_FALSE(created);
  CHECK(ReadFile(dir + "/sweep.json") == before);
  // Another sweep into the same directory is refused.
  CHECK_THROWS_WITH(WriteSweep(kData + "/bad_point_sweep.yaml", dir, &created),
                    Catch::Contains("holds another sweep"));
  // Status files decide the status; a dead running point is interrupted.
  WriteSweepPointStatus(dir, 2, "running", {{"pid", 999999999}});
  json st = ReadJsonFile(dir + "/status/0002.json");
  st["pid"] = 999999999;  // no such process
  WriteFileAtomic(dir + "/status/0002.json", st.dump());
  CHECK(ReadSweepManifest(dir)["points"][2]["status"] == "interrupted");
  WriteSweepPointStatus(dir, 1, "complete");  // but its run directory holds no complete run
  CHECK(ReadSweepManifest(dir)["points"][1]["status"] == "pending");
}

TEST_CASE("A sweep refused at a later point leaves no points and no manifest behind") {
  const fs::path d = TempDir("refused");
  const std::string f = SweepFile(d, "grid:\n  lambda: [1, 2, -3]\n");  // point 2 is refused
  const std::string dir = (d / "sweep").string();
  bool created = false;
  CHECK_THROWS_WITH(WriteSweep(f, dir, &created), Catch::Contains(":3: lambda"));
  CHECK_FALSE(created);
  CHECK_FALSE(PathExists(dir + "/points"));
  CHECK_FALSE(PathExists(dir + "/points.partial"));
  CHECK_FALSE(PathExists(dir + "/sweep.json"));
  // What a killed expansion leaves (points.partial/) does not stop the next one.
  MakeDirectories(dir + "/points.partial");
  WriteFileAtomic(dir + "/points.partial/0000.yaml", "cut");
  fs::create_directories(d / "good");
  const std::string good = SweepFile(d / "good", "grid:\n  lambda: [1, 2]\n");
  WriteSweep(good, dir, &created);
  CHECK(created);
  CHECK(PathExists(dir + "/points/0001.yaml"));
  CHECK_FALSE(PathExists(dir + "/points.partial"));
  // The command removes the directory it made for a refused sweep file, and its new parents.
  const std::string fresh = (d / "new" / "deeper").string();
  const Run r = Sh("sweep " + f + " -o " + fresh + " -q");
  CHECK(r.code == 2);
  CHECK(r.out.find(":3: lambda") != std::string::npos);
  CHECK_FALSE(PathExists((d / "new").string()));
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
