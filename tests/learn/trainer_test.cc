// learn/trainer: the learning loop, its label log, cost files and errors.
#include "learn/trainer.h"

#include <catch2/catch.hpp>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/file_util.h"
#include "learn/kinds/featurized.h"
#include "learn/kinds/neural.h"
#include "learn/linear_rater.h"
#include "learn/posterior.h"
#include "learn/query_selection.h"
#include "tests/learn/learn_test_util.h"

using namespace stylecost;
using namespace stylecost::test;
namespace fs = std::filesystem;

TEST_CASE("A rater crashing mid-batch stops training and loses no label given before") {
  const fs::path dir = test::TempDir("stylecost_train_crash_test");
  TrainOptions o;
  o.config.style = "sad";
  o.config.labels = 8;
  o.config.batch = 4;
  o.label_log = (dir / "labels.jsonl").string();
  const auto scenes = LoadTrainingScenes({"handover"}, {}, PlannerOptions{});
  // Answers five queries, then crashes inside the second batch.
  ExternalRater rater(
      R"(n=0; while read -r line; do n=$((n+1)); if [ $n -gt 5 ]; then exit 9; fi; echo '{"choice": "A"}'; done)",
      30, 1);
  CHECK_THROWS_AS(TrainStyleCost(o, scenes, &rater), RaterError);
  std::ifstream in(o.label_log);
  int lines = 0;
  std::string l;
  while (std::getline(in, l)) {
    const nlohmann::json j = nlohmann::json::parse(l);
    CHECK(j["choice"] == "A");
    CHECK(j["a_waypoints_rad"].size() == 10);
    ++lines;
  }
  CHECK(lines == 5);
}

TEST_CASE("Training with a simulated rater, cost files round-trip and bad ones are rejected") {
  const fs::path dir = test::TempDir("stylecost_train_test");
  const auto robot = Robot();
  for (const std::string kind : {"featurized", "neural"}) {
    TrainOptions o;
    o.config.style = "happy";
    o.config.kind = kind;
    o.config.labels = 8;
    NeuralOptions(o.config).steps = 100;
    const auto scenes = LoadTrainingScenes({"handover"}, {}, PlannerOptions{});
    SimulatedRater rater("happy", 5, 0.05, 1);
    int batches = 0;
    const TrainResult r = TrainStyleCost(o, scenes, &rater, [&](const BatchLog&) { ++batches; });
    CHECK(batches == 2);
    CHECK(r.pairs.size() == 8);
    const std::string path = (dir / (kind + ".json")).string();
    SaveStyleCost(path, r.cost, robot->joint_names);
    const StyleCost back = LoadStyleCost(path, robot);
    CHECK(back.kind_name() == kind);
    CHECK(back.style == "happy");
    for (const LabeledPair& p : r.pairs) CHECK(back.Score(p.a) == Approx(r.cost.Score(p.a)));
    if (const auto w = back.model->Weights()) CHECK(w->values.norm() == Approx(1));
    // Deterministic from the seed: the same run again gives the same labels and cost.
    SimulatedRater rater2("happy", 5, 0.05, 1);
    const TrainResult again = TrainStyleCost(o, scenes, &rater2);
    REQUIRE(again.pairs.size() == r.pairs.size());
    for (size_t i = 0; i < r.pairs.size(); ++i) {
      CHECK(again.pairs[i].choice == r.pairs[i].choice);
      CHECK(again.cost.Score(r.pairs[i].a) == r.cost.Score(r.pairs[i].a));
    }
  }
  auto write = [&](const std::string& name, const nlohmann::json& j) {
    const std::string p = (dir / name).string();
    WriteFileAtomic(p, j.dump());
    return p;
  };
  nlohmann::json good = nlohmann::json::parse(ReadFile((dir / "featurized.json").string()));
  nlohmann::json j = good;
  j["weights"].push_back(1.0);
  CHECK_THROWS_WITH(
      LoadStyleCost(write("w.json", j), robot),
      Catch::Contains(
          "w.json: weights: expected 3 weights (the features' values at T = 10), got 4"));
  j = good;
  j["joint_names"][0] = "shoulder";
  CHECK_THROWS_WITH(LoadStyleCost(write("names.json", j), robot),
                    Catch::Contains("names.json: joint_names: this cost was learned for joints"));
  j = good;
  j["features"][1] = "speed";
  CHECK_THROWS_WITH(LoadStyleCost(write("feat.json", j), robot),
                    Catch::Contains("feat.json: features[1]: unknown feature 'speed'"));
  j = good;
  j["kind"] = "quadratic";
  CHECK_THROWS_WITH(
      LoadStyleCost(write("kind.json", j), robot),
      Catch::Contains(
          "kind: expected \"featurized\", \"neural\" or \"trajectory\", got \"quadratic\""));
  j = nlohmann::json::parse(ReadFile((dir / "neural.json").string()));
  j["params"].erase(0);
  CHECK_THROWS_WITH(LoadStyleCost(write("p.json", j), robot),
                    Catch::Contains("p.json: params: expected 2289 parameters"));
}

TEST_CASE("Training errors name the configuration's field") {
  const auto scenes = LoadTrainingScenes({"handover"}, {}, PlannerOptions{});
  SimulatedRater rater("sad", 5, 0.05, 1);
  TrainOptions o;
  o.config.labels = 0;
  CHECK_THROWS_WITH(TrainStyleCost(o, scenes, &rater),
                    Catch::StartsWith("labels: expected an integer in [1, 100000], got 0"));
  o.config.labels = 4;
  o.config.features = {"height", "wiggle"};
  CHECK_THROWS_WITH(TrainStyleCost(o, scenes, &rater), Catch::StartsWith("features[1]: "));
  o.config.features = {};
  o.config.kind = "neural";
  o.config.strategy = "disagreement";
  CHECK_THROWS_WITH(TrainStyleCost(o, scenes, &rater),
                    Catch::StartsWith("ensemble: disagreement queries for the neural cost need"));
  o.config.kind = "quadratic";
  CHECK_THROWS_WITH(TrainStyleCost(o, scenes, &rater),
                    Catch::StartsWith("kind: expected one of featurized, neural"));
  CHECK_THROWS_WITH(LoadTrainingScenes({"carry", "juggle"}, {}, PlannerOptions{}),
                    Catch::StartsWith("--tasks[1]: "));
}

TEST_CASE("Information-gain training against a linear rater learns its weights and resumes") {
  const auto scenes = LoadTrainingScenes({"carry", "handover"}, {}, PlannerOptions{});
  const auto robot = std::make_shared<RobotModel>(scenes[0].model->world().robot);
  const std::vector<std::string> f{"radius", "height", "orientation"};
  const Eigen::Vector3d truth = Eigen::Vector3d(0.3, 0.9, -0.3).normalized();
  const auto make_rater = [&] {
    return LinearRater(std::make_shared<FeaturizedCost>(robot, f, truth, 10), robot->base_position,
                       150, 0.0, 5);
  };
  LinearRater rater = make_rater();
  const fs::path dir = fs::temp_directory_path() / "stylecost_active_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  TrainOptions o;
  o.config.style = "bench";
  o.config.features = f;
  o.config.labels = 24;
  o.config.strategy = "information_gain";
  o.config.queries.candidates = 12;
  o.label_log = (dir / "labels.jsonl").string();
  const TrainResult r = TrainStyleCost(o, scenes, &rater);
  REQUIRE(r.batches.size() == 6);
  CHECK(r.batches[0].candidates >= 6);
  CHECK(r.batches[1].information > 0);
  CHECK(Cosine(AsFeaturized(r.cost)->featurized().weights(), truth) > 0.9);
  CHECK(r.cost.training["queries"] == "information_gain");
  CHECK(r.cost.training["posterior"]["direction_sd"].size() == 3);
  // A replay of the log asks nothing and gives the same cost.
  TrainOptions again = o;
  again.replay = ReadLabelLog(o.label_log);
  again.label_log = (dir / "again.jsonl").string();
  LinearRater second = make_rater();
  const TrainResult r2 = TrainStyleCost(again, scenes, &second);
  CHECK(second.answered() == 0);
  CHECK(AsFeaturized(r2.cost)->featurized().weights() ==
        AsFeaturized(r.cost)->featurized().weights());
  // A changed strategy is refused, naming it.
  again.config.strategy = "random";
  try {
    TrainStyleCost(again, scenes, &second);
    FAIL("a changed strategy replayed");
  } catch (const InputError& e) {
    CHECK_THAT(e.what(), Catch::Contains("information_gain") && Catch::Contains("random"));
  }
  fs::remove_all(dir);
}
