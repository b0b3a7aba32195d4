// Bad input is exit 2 with a message naming the file (and line) and the field, never a crash
// or exit 3: the reproducers of ../shared/repro, kept in tests/data/repro.
#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "core/file_util.h"
#include "tests/test_util.h"

using namespace stylecost;
namespace fs = std::filesystem;

namespace {

const std::string kRepro = std::string(STYLECOST_TEST_DATA) + "/repro/";

using Run = test::ShRun;
using test::Sh;

void ExpectBadInput(const std::string& args, const std::vector<std::string>& parts) {
  const Run r = Sh(args);
  INFO(args << "\n" << r.out);
  CHECK(r.code == 2);
  for (const auto& p : parts) CHECK(r.out.find(p) != std::string::npos);
  CHECK(r.out.find("internal error") == std::string::npos);
}

}  // namespace

TEST_CASE("YAML keys that are lists or maps, and repeated keys, are bad input at their line") {
  ExpectBadInput("run " + kRepro + "nonscalar_key_experiment.yaml --check",
                 {"nonscalar_key_experiment.yaml:3: key: a key must be text, got a list"});
  ExpectBadInput("plan " + kRepro + "nonscalar_key_task.yaml",
                 {"nonscalar_key_task.yaml:3: key: a key must be text, got a mapping"});
  ExpectBadInput("plan " + kRepro + "duplicate_key_task.yaml",
                 {"duplicate_key_task.yaml:5: T: duplicate key"});
}

TEST_CASE("Numbers that overflow and documents nested too deep are bad input naming the file") {
  const std::string scene = test::ScenePath("carry");
  ExpectBadInput(
      "plan carry --instance left_to_right --cost " + kRepro + "number_overflow_cost.json",
      {"number_overflow_cost.json: not valid JSON", "number overflow parsing '1e999' at line 23"});
  ExpectBadInput("simulate " + kRepro + "number_overflow_traj.json --model " + scene,
                 {"number_overflow_traj.json: not valid JSON",
                  "number overflow parsing '-1e999' at line 24, column 17"});
  // A cost file whose training record nests 100,000 deep (../shared/repro/deep_json.py): refused
  // at parse time instead of overflowing the stack when copied.
  const fs::path dir = fs::temp_directory_path() / "stylecost_bad_input_test";
  fs::create_directories(dir);
  nlohmann::json cost = ReadJsonFile(kRepro + "cost_T_mismatch.json");
  cost["T"] = 10;
  std::string text = cost.dump();
  const int n = 100000;
  std::string deep;
  deep.reserve(6 * n + 1);
  for (int i = 0; i < n; ++i) deep += "{\"a\":";
  deep += "1" + std::string(n, '}');
  text.insert(text.size() - 1, ",\"deep_training\":" + deep);
  const std::string path = (dir / "deep.json").string();
  std::ofstream(path) << text;
  ExpectBadInput("plan carry --instance left_to_right --cost " + path,
                 {"deep.json: not valid JSON: nested deeper than 64 levels"});
  // 64 levels are fine for the parser, 65 are not.
  std::string ok;
  for (int i = 0; i < 64; ++i) ok += "[";
  ok += std::string(64, ']');
  std::string error;
  CHECK(TryParseJson(ok, &error));
  CHECK_FALSE(TryParseJson("[" + ok + "]", &error));
  CHECK(error == "nested deeper than 64 levels at line 1, column 65");
  // A key twice in one object is refused where it repeats (nlohmann would keep the last);
  // brackets and quotes inside strings are text, the same key in another object is fine.
  CHECK(TryParseJson(R"({"a": {"a": 1}, "b": "]}{[\""})", &error));
  CHECK_FALSE(TryParseJson("{\"a\": 1,\n \"b\": \"{[\\\"\", \"a\": 2}", &error));
  CHECK(error == "duplicate key 'a' at line 2, column 15 (each key may appear once in an object)");
}

TEST_CASE("A cost file for another T, and huge T or durations, are bad input with bounds") {
  ExpectBadInput("plan carry --instance left_to_right --cost " + kRepro + "cost_T_mismatch.json",
                 {"cost_T_mismatch.json: T: the featurized cost was learned for T = 3 waypoints, "
                  "but the plan has 10"});
  ExpectBadInput(
      "simulate " + kRepro + "huge_duration_traj.json --model " + test::ScenePath("carry"),
      {"huge_duration_traj.json: duration_s: expected a positive number of seconds <= "
       "600"});
  const fs::path dir = fs::temp_directory_path() / "stylecost_bad_input_test";
  fs::create_directories(dir);
  const std::string base = "name: big\ntasks: [{task: carry}]\nstyles: [{name: sad}]\n";
  std::ofstream(dir / "bigT.yaml") << base << "T: 1000000\n";
  ExpectBadInput("run " + (dir / "bigT.yaml").string() + " --check",
                 {"bigT.yaml:4: T: expected an integer in [3, 1000], got 1000000"});
  std::ofstream(dir / "longd.yaml") << base << "duration: 1e9\n";
  ExpectBadInput("run " + (dir / "longd.yaml").string() + " --check",
                 {"longd.yaml:4: duration: expected a positive number <= 600"});
  std::ofstream(dir / "inputs.yaml") << base << "neural:\n  inputs: magic\n";
  ExpectBadInput("run " + (dir / "inputs.yaml").string() + " --check",
                 {"inputs.yaml:5: neural.inputs: expected one of paper, motion, got 'magic'"});
  std::ofstream(dir / "descr.yaml") << base << "trajectory:\n  estimate: median\n";
  ExpectBadInput("run " + (dir / "descr.yaml").string() + " --check",
                 {"descr.yaml:5: trajectory.estimate: expected one of mean, map, got 'median'"});
  std::ofstream(dir / "task.yaml") << "scene: carry\nT: 5000\n";
  ExpectBadInput("plan " + (dir / "task.yaml").string(),
                 {"task.yaml:2: T: expected an integer in [3, 1000]"});
}

TEST_CASE("Trajectory files name their scene so that a moved file or checkout still works") {
  const fs::path dir = fs::temp_directory_path() / "stylecost_moved_files";
  fs::remove_all(dir);
  fs::create_directories(dir / "a");
  const std::string t = (dir / "a/t.json").string();
  Run r = Sh("plan carry --instance left_to_right -o " + t);
  INFO(r.out);
  REQUIRE(r.code == 0);
  nlohmann::json j = ReadJsonFile(t);
  CHECK(j["scene"] == "carry");  // a shipped scene by its name, not this checkout's path
  fs::create_directories(dir / "b/c");
  fs::copy_file(t, dir / "b/c/moved.json");
  r = Sh("simulate " + (dir / "b/c/moved.json").string());
  CHECK(r.code == 0);
  // A file from another checkout (its absolute path does not exist here): the shipped scene.
  j["scene"] = "/home/colleague/stylecost/assets/scenes/carry/scene.xml";
  std::ofstream(dir / "b/other.json") << j.dump();
  r = Sh("simulate " + (dir / "b/other.json").string());
  INFO(r.out);
  CHECK(r.code == 0);
  // A scene of one's own: relative to the file, so both move together.
  CHECK(SceneReference(DefaultAssetsDir() + "/scenes/place/scene.xml", t) == "place");
  CHECK(SceneReference((dir / "scenes/x.xml").string(), t) == "../scenes/x.xml");
  CHECK(ResolveSceneReference("../scenes/x.xml", t) == (dir / "scenes/x.xml").string());
  CHECK(ResolveSceneReference("carry", t) == DefaultAssetsDir() + "/scenes/carry/scene.xml");
  // A missing scene is bad input naming the file's scene, and --model still overrides.
  j["scene"] = "nosuchscene";
  std::ofstream(dir / "b/missing.json") << j.dump();
  r = Sh("simulate " + (dir / "b/missing.json").string());
  CHECK(r.code == 2);
  CHECK(r.out.find("missing.json: scene: ") != std::string::npos);
  r = Sh("simulate " + (dir / "b/missing.json").string() + " --model " + DefaultAssetsDir() +
         "/scenes/carry/scene.xml");
  CHECK(r.code == 0);
}

TEST_CASE("SIGTERM to stylecost alone says how to resume and leaves no job behind") {
  const fs::path dir = fs::temp_directory_path() / "stylecost_sigterm_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string out = (dir / "run").string();
  const std::string err = (dir / "err.txt").string();
  const std::string script = std::string(test::StylecostBinary()) + " run " + STYLECOST_SOURCE_DIR +
                             "/experiments/quickstart.yaml -o " + out + " 2> " + err +
                             " > /dev/null & pid=$!; sleep 2; kill -TERM $pid; wait $pid; "
                             "echo rc=$?; sleep 0.5; pgrep -f -- '" +
                             out + "' | wc -l";
  const std::string file = (dir / "kill.sh").string();  // its command line names no run
  std::ofstream(file) << script << "\n";
  FILE* p = popen(("sh " + file).c_str(), "r");
  std::string o;
  char buf[512];
  while (size_t n = fread(buf, 1, sizeof buf, p)) o.append(buf, n);
  pclose(p);
  INFO(o);
  CHECK(o.find("rc=143") != std::string::npos);  // died of SIGTERM
  CHECK(o.substr(o.find("rc=143") + 7).find_first_not_of(" \n0") == std::string::npos);  // 0 left
  CHECK(ReadFile(err).find("interrupted; run the same command again to resume") !=
        std::string::npos);
}

TEST_CASE("Inputs that tools/fuzz/fuzz.sh found (directories and over-long names) are bad input") {
  const std::string seeds = std::string(STYLECOST_SOURCE_DIR) + "/tests/fuzz/seeds/";
  // A sweep whose base is a directory was exit 3 (an ios_base::failure reading it).
  ExpectBadInput("sweep " + seeds + "sweep/regression_base_is_a_directory.yaml -o " +
                     (fs::temp_directory_path() / "stylecost_sweep_dir_base").string(),
                 {"regression_base_is_a_directory.yaml:3: base: expected an experiment file, got "
                  "a directory"});
  // A scene name longer than a file name may be was exit 3 (std::filesystem threw).
  ExpectBadInput("plan " + seeds + "task/regression_scene_name_too_long.yaml",
                 {"regression_scene_name_too_long.yaml:", "scene: no scene '"});
  // An experiment file that is a directory.
  ExpectBadInput("run " + seeds + " --check", {"is a directory"});
}
