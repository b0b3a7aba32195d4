// The stylecost program: exit codes, messages and output files.
#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <string>

#include "core/error.h"
#include "core/trajectory_io.h"

using namespace stylecost;
namespace fs = std::filesystem;

namespace {
struct Run {
  int code;
  std::string out;
};
Run Sh(const std::string& args) {
  const std::string cmd = std::string(STYLECOST_BINARY) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int st = pclose(p);
  return {WEXITSTATUS(st), out};
}
}  // namespace

TEST_CASE("stylecost plan writes a trajectory file that reads back") {
  const fs::path dir = fs::temp_directory_path() / "stylecost_cli_test";
  fs::create_directories(dir);
  const std::string out = (dir / "t.json").string();
  const Run r = Sh("plan handover --instance table_near_to_person -o " + out);
  INFO(r.out);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("success"));
  const TrajectoryFile f = ReadTrajectoryFile(out);
  CHECK(f.joint_names.size() == 7);
  CHECK(f.trajectory.num_waypoints() == 10);
  CHECK(f.provenance["result"]["status"] == "success");
  CHECK(f.provenance["instance"] == "table_near_to_person");
  CHECK(f.provenance["result"]["restarts"] == 0);  // an easy instance needs no restart
  CHECK(f.provenance["result"]["min_clearance_m"].get<double>() >= 0.0);
}

TEST_CASE("Bad flags and inputs exit non-zero with a message") {
  Run r = Sh("plan carry --T 2");
  CHECK(r.code != 0);
  CHECK_THAT(r.out, Catch::Contains("--T"));
  r = Sh("frobnicate");
  CHECK(r.code != 0);
  r = Sh("plan carry --instance nosuch");
  CHECK(r.code == 2);
  CHECK_THAT(r.out, Catch::Contains("has no instance 'nosuch'"));
  r = Sh("plan /nonexistent/task.yaml");
  CHECK(r.code == 2);
  CHECK_THAT(r.out, Catch::Contains("/nonexistent/task.yaml: file not found"));
  r = Sh("plan --help");
  CHECK(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("--instance"));
}

TEST_CASE("Bad trajectory files are rejected with the field named") {
  const fs::path dir = fs::temp_directory_path() / "stylecost_io_test";
  fs::create_directories(dir);
  auto write = [&](const std::string& name, const std::string& text) {
    const std::string p = (dir / name).string();
    FILE* f = fopen(p.c_str(), "w");
    fputs(text.c_str(), f);
    fclose(f);
    return p;
  };
  const std::string head =
      R"({"format": "stylecost.trajectory", "version": 1, "joint_names": ["a", "b"], )";
  CHECK_THROWS_WITH(
      ReadTrajectoryFile(write(
          "ragged.json", head + R"("duration_s": 1, "waypoints_rad": [[0, 0], [1], [2, 2]]})")),
      Catch::Contains("waypoints_rad[1]: expected 2 joint values"));
  CHECK_THROWS_WITH(
      ReadTrajectoryFile(write(
          "neg.json", head + R"("duration_s": -1, "waypoints_rad": [[0, 0], [1, 1], [2, 2]]})")),
      Catch::Contains("duration must be a positive number"));
  CHECK_THROWS_WITH(
      ReadTrajectoryFile(write(
          "nan.json", head + R"("duration_s": 1, "waypoints_rad": [[0, 0], [NaN, 1], [2, 2]]})")),
      Catch::Contains("not valid JSON"));
  CHECK_THROWS_WITH(ReadTrajectoryFile((dir / "none.json").string()),
                    Catch::Contains("none.json: cannot open file"));
}
