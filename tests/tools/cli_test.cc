// The stylecost program: exit codes, messages and output files.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "core/error.h"
#include "core/file_util.h"
#include "core/trajectory_io.h"
#include "tests/test_util.h"
#include "tools/cli/command_util.h"

using namespace stylecost;
namespace fs = std::filesystem;

namespace {
using Run = test::ShRun;
using test::Sh;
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
    return test::WriteText(dir, name, text);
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
      Catch::Contains("neg.json: duration_s: expected a positive number of seconds, got -1"));
  CHECK_THROWS_WITH(
      ReadTrajectoryFile(write(
          "nan.json", head + R"("duration_s": 1, "waypoints_rad": [[0, 0], [NaN, 1], [2, 2]]})")),
      Catch::Contains("not valid JSON"));
  CHECK_THROWS_WITH(ReadTrajectoryFile((dir / "none.json").string()),
                    Catch::Contains("none.json: file not found"));
}

namespace {
// Plans one handover instance into dir/t.json (the scene is recorded in the file).
std::string PlannedTrajectory(const fs::path& dir) {
  fs::create_directories(dir);
  const std::string out = (dir / "t.json").string();
  const Run r = Sh("plan handover --instance table_near_to_person -q -o " + out);
  REQUIRE(r.code == 0);
  return out;
}
}  // namespace

TEST_CASE("stylecost simulate and render write tracked motions and clips") {
  const fs::path dir = fs::temp_directory_path() / "stylecost_cli_sim_test";
  fs::remove_all(dir);
  const std::string traj = PlannedTrajectory(dir);
  Run r = Sh("simulate " + traj + " -o " + (dir / "tracked.json").string());
  INFO(r.out);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("tracked:") && Catch::Contains("real-time factor"));
  const nlohmann::json j = nlohmann::json::parse(ReadFile((dir / "tracked.json").string()));
  CHECK(j["format"] == "stylecost.tracked");
  CHECK(j["waypoints"]["ee"]["position_m"].size() == 10);
  CHECK(j["report"]["collided"] == false);
  CHECK(j["provenance"]["instance"] == "table_near_to_person");

  // Render with DISPLAY unset: a side-by-side query clip and a still.
  r = Sh("render " + traj + " --side-by-side " + traj + " --width 320 --height 240 -o " +
         (dir / "q.mp4").string());
  INFO(r.out);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("rendering: frame 106/106"));  // progress (3 s + 0.5 s hold)
  CHECK_THAT(r.out, Catch::Contains("106 frames 640x240"));
  r = Sh("render " + traj + " --preset study --frame 3 -o " + (dir / "s.png").string());
  INFO(r.out);
  REQUIRE(r.code == 0);
  CHECK(fs::file_size(dir / "s.png") > 10000);
  r = Sh("render " + traj + " -q --fps 10 --hold 0 -o " + (dir / "c.webm").string());
  INFO(r.out);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("31 frames 640x480"));
}

TEST_CASE("simulate and render reject bad input with a message and write nothing") {
  const fs::path dir = fs::temp_directory_path() / "stylecost_cli_sim_bad_test";
  fs::remove_all(dir);
  const std::string traj = PlannedTrajectory(dir);
  nlohmann::json good = nlohmann::json::parse(ReadFile(traj));
  auto variant = [&](const std::string& name, const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json j = good;
    edit(j);
    const std::string p = (dir / name).string();
    std::string text = j.dump();
    const size_t at = text.find("\"NAN\"");
    if (at != std::string::npos) text.replace(at, 5, "NaN");  // what Python's json writes
    FILE* f = fopen(p.c_str(), "w");
    fputs(text.c_str(), f);
    fclose(f);
    return p;
  };
  const std::string six = variant("six.json", [](nlohmann::json& j) {
    j["joint_names"].erase(6);
    for (auto& w : j["waypoints_rad"]) w.erase(6);
  });
  const std::string nan =
      variant("nan.json", [](nlohmann::json& j) { j["waypoints_rad"][4][2] = "NAN"; });
  const std::string neg = variant("neg.json", [](nlohmann::json& j) { j["duration_s"] = -2; });
  const std::string noscene = variant("noscene.json", [](nlohmann::json& j) { j.erase("scene"); });
  const std::string broken = std::string(STYLECOST_TEST_DATA) + "/broken.xml";
  struct Case {
    std::string args, expect;
  };
  const std::vector<Case> cases = {
      {(dir / "missing.json").string(), "missing.json: file not found"},
      {six, "six.json: joint_names: the trajectory has 6 joints"},
      {nan, "nan.json: not valid JSON"},
      {neg, "neg.json: duration_s: expected a positive number of seconds, got -2"},
      {noscene, "noscene.json: no \"scene\" field naming the model; give --model"},
      {traj + " --model " + broken, "broken.xml:4: not a valid XML file"},
  };
  for (const char* cmd : {"simulate", "render"})
    for (const Case& c : cases) {
      const std::string out =
          (dir / (std::string(cmd) == "render" ? "out.mp4" : "out.json")).string();
      const Run r = Sh(std::string(cmd) + " " + c.args + " -o " + out);
      INFO(cmd << " " << c.args << ": " << r.out);
      CHECK(r.code == 2);
      CHECK_THAT(r.out, Catch::Contains(c.expect));
      CHECK_FALSE(fs::exists(out));
      CHECK_FALSE(fs::exists(out + ".partial"));
    }
  Run r = Sh("render " + traj + " -o " + (dir / "x.avi").string());
  CHECK(r.code == 2);
  CHECK_THAT(r.out, Catch::Contains("unknown video type '.avi'"));
  r = Sh("render " + traj + " --camera top -o " + (dir / "x.mp4").string());
  CHECK(r.code == 2);
  CHECK_THAT(r.out, Catch::Contains("no camera named 'top'"));
  CHECK_FALSE(fs::exists(dir / "x.mp4"));
  r = Sh("render " + traj + " --preset pretty -o " + (dir / "x.mp4").string());
  CHECK(r.code != 0);
  CHECK_THAT(r.out, Catch::Contains("--preset"));
  r = Sh("render " + traj + " --frame 5000 -o " + (dir / "x.png").string());
  CHECK(r.code == 2);
  CHECK_THAT(r.out, Catch::Contains("--frame: 5000 is outside the clip's 106 frames"));
  CHECK_FALSE(fs::exists(dir / "x.png"));
}

TEST_CASE("stylecost train learns a cost file that plan uses, bad training requests fail clearly") {
  const fs::path dir = fs::temp_directory_path() / "stylecost_cli_train_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string cost = (dir / "sad.cost.json").string();
  Run r =
      Sh("train --style sad --cost featurized --labels 6 --batch 3 --tasks handover -o " + cost);
  INFO(r.out);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("batch  2:   6/6 labels") && Catch::Contains("w_sad: radius"));
  const nlohmann::json j = nlohmann::json::parse(ReadFile(cost));
  CHECK(j["format"] == "stylecost.cost");
  CHECK(j["kind"] == "featurized");
  CHECK(j["training"]["labels"] == 6);
  // One line per answer in the label log.
  const std::string log = ReadFile(cost + ".labels.jsonl");
  CHECK(std::count(log.begin(), log.end(), '\n') == 6);
  r = Sh("plan handover --instance table_near_to_person --cost " + cost + " -o " +
         (dir / "t.json").string());
  INFO(r.out);
  CHECK(r.code == 0);
  const TrajectoryFile planned = ReadTrajectoryFile((dir / "t.json").string());
  CHECK(planned.provenance["cost"] == "1 * style + 1 * ssd");
  CHECK(planned.provenance["cost_file"] == cost);
  CHECK(planned.provenance["result"]["cost_terms"].contains("style"));

  // The neural cost with an external rater program, one written for protocol 1 (no ids): it is
  // refused unless protocol 1 is asked for.
  const std::string nn = (dir / "happy.nn.json").string();
  const std::string v1 =
      "train --style happy --cost nn --labels 4 --steps 50 --tasks handover --rater external "
      "--rater-command \"while read -r l; do echo '{\\\"choice\\\": \\\"B\\\"}'; done\" -o " +
      nn;
  r = Sh(v1);
  CHECK(r.code == 4);
  CHECK_THAT(r.out, Catch::Contains("query 1") && Catch::Contains("carries no \"id\""));
  fs::remove(nn + ".labels.jsonl");
  r = Sh(v1 + " --rater-protocol 1");
  INFO(r.out);
  REQUIRE(r.code == 0);
  CHECK(nlohmann::json::parse(ReadFile(nn))["kind"] == "neural");
  CHECK_THAT(ReadFile(nn + ".labels.jsonl"), Catch::Contains("\"choice\":\"B\""));

  // Bad requests.
  r = Sh("train --style angry --labels 4 -o " + (dir / "x.json").string());
  CHECK(r.code == 2);
  CHECK_THAT(r.out, Catch::Contains("no definition for style 'angry'"));
  CHECK_FALSE(fs::exists(dir / "x.json"));
  r = Sh("train --style sad --labels 4 --tasks handover -o " + cost);  // its log exists
  CHECK(r.code == 2);
  CHECK_THAT(r.out, Catch::Contains("the label log exists"));
  r =
      Sh("train --style sad --labels 4 --tasks handover --rater external --rater-command "
         "\"read -r l; echo nonsense\" -o " +
         (dir / "y.json").string());
  CHECK(r.code == 4);
  CHECK_THAT(r.out, Catch::Contains("malformed answer 'nonsense'"));
  CHECK_FALSE(fs::exists(dir / "y.json"));
  r = Sh("train --style sad --cost quadratic -o " + (dir / "z.json").string());
  CHECK(r.code != 0);
  CHECK_THAT(r.out, Catch::Contains("--cost"));
  r = Sh("plan handover --cost " + (dir / "missing.json").string());
  CHECK(r.code == 2);
  CHECK_THAT(r.out, Catch::Contains("missing.json: file not found"));
}

TEST_CASE("stylecost train --queries, and bench-queries writes its figures") {
  const fs::path dir = fs::temp_directory_path() / "stylecost_cli_queries_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  Run r = Sh("train --style sad --cost nn --queries disagreement --labels 4 --tasks handover -o " +
             (dir / "a.json").string());
  CHECK(r.code == 2);
  CHECK_THAT(r.out, Catch::Contains("--ensemble: disagreement queries for the neural cost need an "
                                    "ensemble of at least 2 networks, got 1"));
  r = Sh("train --style sad --queries magic -o " + (dir / "b.json").string());
  CHECK(r.code != 0);
  CHECK_THAT(r.out, Catch::Contains("--queries"));
  r = Sh("train --style sad --queries random --labels 4 --tasks handover -o " +
         (dir / "c.json").string());
  INFO(r.out);
  REQUIRE(r.code == 0);
  CHECK(nlohmann::json::parse(ReadFile((dir / "c.json").string()))["training"]["queries"] ==
        "random");

  const std::string out = (dir / "bench").string();
  r =
      Sh("bench-queries --settings happy_sad --strategies random,information_gain --seeds 2 "
         "--budgets 4,8 --candidates 8 --instances 2 --no-plots -o " +
         out);
  INFO(r.out);
  REQUIRE(r.code == 0);
  const nlohmann::json j = nlohmann::json::parse(ReadFile(out + "/bench_queries.json"));
  REQUIRE(j["results"].size() == 2);
  CHECK(j["settings"]["happy_sad"]["beta"].get<double>() > 0);
  for (const auto& row : j["results"]) {
    CHECK(row["runs"] == 2);
    REQUIRE(row["budgets"].size() == 2);
    for (const auto& b : row["budgets"]) {
      const double m = b["alignment"]["median"];
      CHECK(m >= -1);
      CHECK(m <= 1);
      CHECK(b["alignment"]["p10"].get<double>() <= b["alignment"]["p90"].get<double>());
    }
    CHECK(row["noise_free_agreement"].get<double>() > 0.5);
  }
  CHECK(fs::exists(out + "/runs/happy_sad-information_gain-1.json"));
  // A second call finds every run done and only aggregates.
  r =
      Sh("bench-queries --settings happy_sad --strategies random,information_gain --seeds 2 "
         "--budgets 4,8 --candidates 8 --instances 2 --no-plots -o " +
         out);
  CHECK(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("4 runs (4 done before)"));
  fs::remove_all(dir);
}

TEST_CASE("stylecost pretrain learns a body from label logs that train starts from") {
  const fs::path dir = fs::temp_directory_path() / "stylecost_cli_pretrain_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string d = dir.string();
  for (const char* style : {"happy", "sad"}) {
    const Run r = Sh(std::string("train --style ") + style +
                     " --cost nn --labels 6 --batch 3 --steps 30 --tasks handover -o " + d + "/" +
                     style + ".json");
    INFO(r.out);
    REQUIRE(r.code == 0);
  }
  const std::string body = d + "/body.json";
  Run r = Sh("pretrain " + d + "/happy.json.labels.jsonl " + d +
             "/sad.json.labels.jsonl --neural-steps 100 -o " + body);
  INFO(r.out);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out,
             Catch::Contains("6 answered pairs") && Catch::Contains("use it as neural.pretrained"));
  const nlohmann::json b = nlohmann::json::parse(ReadFile(body));
  CHECK(b["format"] == "stylecost-neural-body");
  CHECK(b["styles"] == nlohmann::json({"happy", "sad"}));
  CHECK(b["pairs"] == nlohmann::json({6, 6}));
  CHECK(b["layers"] == nlohmann::json({21, 42, 21, 42}));
  // A new style's network starts from it: its hidden layers are the body's, bit for bit.
  const std::string cost = d + "/hesitant.json";
  r =
      Sh("train --style hesitant --cost nn --labels 3 --batch 3 --steps 30 --tasks handover "
         "--neural-pretrained " +
         body + " -o " + cost);
  INFO(r.out);
  REQUIRE(r.code == 0);
  const nlohmann::json c = nlohmann::json::parse(ReadFile(cost));
  CHECK(c["training"]["pretrained"]["styles"] == nlohmann::json({"happy", "sad"}));
  const size_t hidden = 21 * 42 + 42 + 42 * 21 + 21;  // the hidden layers' parameters come first
  REQUIRE(c["params"].size() > hidden);
  bool same = true;
  for (size_t i = 0; i < hidden; ++i) same = same && c["params"][i] == b["params"][i];
  CHECK(same);
  CHECK(c["input_mean"] == b["input_mean"]);
  // bench-queries' "+pretrained" learners: each run's body never saw the style it learns.
  r =
      Sh("bench-queries --seeds 0 --neural-seeds 1 --learners neural:paper+pretrained "
         "--neural-styles sad --neural-budgets 4 --heldout-pairs 12 --pretrain-styles "
         "happy,sad,nervous --pretrain-labels 16 --pretrain-steps 20 --nn-steps 20 --no-plots -o " +
         d + "/bq");
  INFO(r.out);
  REQUIRE(r.code == 0);
  const nlohmann::json pre = nlohmann::json::parse(ReadFile(d + "/bq/bodies/paper-for-sad-0.json"));
  CHECK(pre["styles"] == nlohmann::json({"happy", "nervous"}));
  CHECK(nlohmann::json::parse(
            ReadFile(d + "/bq/runs/neural_paper+pretrained-sad-random-0.json"))["pretrained"] ==
        d + "/bq/bodies/paper-for-sad-0.json");
  r = Sh(
      "bench-queries --seeds 0 --neural-seeds 1 --learners trajectory+pretrained --no-plots -o " +
      d + "/bq2");
  CHECK(r.code == 2);
  CHECK_THAT(r.out, Catch::Contains("only neural learners start from a pretrained body"));
  // Bad requests: exit 2, the file and what was wrong, before any label is asked.
  r = Sh("pretrain " + d + "/missing.jsonl -o " + d + "/b2.json");
  CHECK(r.code == 2);
  CHECK_THAT(r.out, Catch::Contains("missing.jsonl: no such label log"));
  CHECK_FALSE(fs::exists(d + "/b2.json"));
  r = Sh("pretrain " + d + "/happy.json.labels.jsonl --styles nervous -o " + d + "/b2.json");
  CHECK(r.code == 2);
  CHECK_THAT(r.out, Catch::Contains("no answered query of style 'nervous'"));
  for (const auto& [flags, what] : std::vector<std::pair<std::string, std::string>>{
           {"--neural-pretrained " + cost, "format: expected \"stylecost-neural-body\""},
           {"--neural-pretrained " + body + " --neural-inputs motion", "reads the 'paper' inputs"},
           {"--neural-pretrained " + d + "/nothing.json", "nothing.json"}}) {
    r = Sh("train --style nervous --cost nn --labels 3 --tasks handover " + flags + " -o " + d +
           "/n.json");
    INFO(r.out);
    CHECK(r.code == 2);
    CHECK_THAT(r.out, Catch::Contains("--neural-pretrained: ") && Catch::Contains(what));
    CHECK_FALSE(fs::exists(d + "/n.json.labels.jsonl"));
  }
}

TEST_CASE("stylecost plan blends learned costs with weights") {
  const fs::path dir = fs::temp_directory_path() / "stylecost_cli_blend_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string data = std::string(STYLECOST_TEST_DATA) + "/learned_costs/";
  const std::string hes = data + "trajectory_hesitant_bench11.cost.json",
                    sad = data + "neural_motion_sad_bench11.cost.json";
  const std::string plan = "plan handover --instance table_near_to_person -o ";
  Run r = Sh(plan + (dir / "blend.json").string() + " --cost " + hes + ":0.7 --cost " + sad +
             ":0.3 --lambda 2");
  INFO(r.out);
  REQUIRE(r.code == 0);
  const TrajectoryFile f = ReadTrajectoryFile((dir / "blend.json").string());
  CHECK(f.provenance["cost"] == "0.7 * hesitant + 0.3 * sad + 2 * ssd");
  REQUIRE(f.provenance["cost_files"].size() == 2);
  CHECK(f.provenance["cost_files"][1]["weight"] == 0.3);
  CHECK(f.provenance["cost_files"][1]["style"] == "sad");
  const auto& t = f.provenance["result"]["cost_terms"];
  CHECK(std::abs(f.provenance["result"]["cost"].get<double>() -
                 (0.7 * t["hesitant"].get<double>() + 0.3 * t["sad"].get<double>() +
                  2 * t["ssd"].get<double>())) < 1e-9);
  // One file with weight 1 is the plain cost file, bit for bit.
  r = Sh(plan + (dir / "one.json").string() + " --cost " + hes + ":1");
  REQUIRE(r.code == 0);
  r = Sh(plan + (dir / "plain.json").string() + " --cost " + hes);
  REQUIRE(r.code == 0);
  CHECK(ReadTrajectoryFile((dir / "one.json").string()).trajectory.waypoints ==
        ReadTrajectoryFile((dir / "plain.json").string()).trajectory.waypoints);
  CHECK(ReadTrajectoryFile((dir / "plain.json").string()).provenance["cost_file"] == hes);
  // A blend file gives the same plan as the flags; its lambda wins; its files are relative to it.
  fs::copy_file(hes, dir / "h.cost.json");
  WriteBlendFile((dir / "b.blend.yaml").string(),
                 {{{"file", (dir / "h.cost.json").string()}, {"weight", 0.7}},
                  {{"file", sad}, {"weight", 0.3}}},
                 2.0);
  CHECK_THAT(ReadFile((dir / "b.blend.yaml").string()), Catch::Contains("file: h.cost.json"));
  r = Sh(plan + (dir / "yaml.json").string() + " --cost " + (dir / "b.blend.yaml").string() +
         " --lambda 5");
  INFO(r.out);
  REQUIRE(r.code == 0);
  const TrajectoryFile y = ReadTrajectoryFile((dir / "yaml.json").string());
  CHECK(y.provenance["cost"] == "0.7 * hesitant + 0.3 * sad + 2 * ssd");
  CHECK(y.provenance["lambda"] == 2.0);
  CHECK(y.trajectory.waypoints == f.trajectory.waypoints);
  for (const auto& [text, what] : std::vector<std::pair<std::string, std::string>>{
           {"costs: []\n", "b2.yaml:1: costs: expected a list of {file, weight}"},
           {"costs:\n  - {file: h.cost.json, weight: -1}\n",
            ":2: costs[0].weight: expected a "
            "number >= 0"},
           {"costs:\n  - {file: h.yaml}\n", "costs[0].file: expected a cost file (.json)"},
           {"lambda: 1\ncosts:\n  - {file: h.cost.json, wieght: 1}\n",
            ":3: costs[0].wieght: unknown key"},
           {"costs:\n  - {file: none.cost.json}\n", "none.cost.json"}}) {
    WriteFileAtomic((dir / "b2.yaml").string(), text);
    r = Sh(plan + (dir / "bad.json").string() + " --cost " + (dir / "b2.yaml").string());
    INFO(text << "\n" << r.out);
    CHECK(r.code == 2);
    CHECK_THAT(r.out, Catch::Contains(what));
    CHECK_FALSE(fs::exists(dir / "bad.json"));
  }
  for (const auto& [flags, what] : std::vector<std::pair<std::string, std::string>>{
           {" --cost " + hes + ":-1", "expected FILE.json:WEIGHT with a weight >= 0, got '-1'"},
           {" --cost " + hes + ":much", "got 'much'"},
           {" --cost ssd --cost " + hes, "ssd is the base term"},
           {" --cost " + data + "none.json:0.5", "none.json"}}) {
    r = Sh(plan + (dir / "bad.json").string() + flags);
    INFO(flags << "\n" << r.out);
    CHECK(r.code == 2);
    CHECK_THAT(r.out, Catch::Contains(what));
    CHECK_FALSE(fs::exists(dir / "bad.json"));
  }
}
