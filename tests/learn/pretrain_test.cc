// learn/pretrain and the pretraining half of learn/preferences: one head per style over shared
// hidden layers, a head-only fine-tune from a body, body files and label logs as training data.
#include "learn/pretrain.h"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/file_util.h"
#include "learn/style_cost.h"
#include "sim/executor.h"
#include "tests/learn/learn_test_util.h"

using namespace stylecost;
using namespace stylecost::test;
namespace fs = std::filesystem;

namespace {

// The hand's mean height above the base (m): "high" prefers it high, "low" low; "mid" prefers it
// near 0.3 m (a V shape neither head is).
double Height(const WaypointStates& s) { return s.position.row(2).mean() - s.base.z(); }

NeuralBody HighLowBody(const std::shared_ptr<const RobotModel>& robot, std::mt19937_64* rng) {
  const auto high =
      DrawPairs([](const WaypointStates& s) { return -10 * Height(s); }, 3, 200, *robot, rng);
  const auto low =
      DrawPairs([](const WaypointStates& s) { return 10 * Height(s); }, 3, 200, *robot, rng);
  NeuralTrainOptions o;
  o.steps = 800;
  o.rotations = 1;
  return PretrainNeural(robot, {{"high", high}, {"low", low}}, o, nullptr);
}

// A fresh directory under the system's temporary one.
std::string FreshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("stylecost_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

std::string Slurp(const std::string& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace

TEST_CASE("Pretraining learns one head per style over shared hidden layers") {
  const auto robot = Robot();
  std::mt19937_64 rng(5);
  const NeuralBody body = HighLowBody(robot, &rng);
  REQUIRE(body.net.sizes() == std::vector<int>{21, 42, 21, 42});
  CHECK(body.styles == std::vector<std::string>{"high", "low"});
  CHECK(body.pairs == std::vector<int>{200, 200});
  // Opposite styles: one output layer for both could order at most half of each right.
  const auto high_test =
      DrawPairs([](const WaypointStates& s) { return -Height(s); }, 1e6, 200, *robot, &rng);
  for (int k = 0; k < 2; ++k) {
    const NeuralCost head(robot, NeuralHead(body, k), body.input_mean, body.input_scale);
    const double acc =
        PreferenceAccuracy([&](const WaypointStates& s) { return head.Value(s); }, high_test);
    INFO("head " << body.styles[k] << ": accuracy on high's held-out pairs " << acc);
    CHECK((k == 0 ? acc >= 0.85 : acc <= 0.15));
  }
  CHECK(body.training_accuracy >= 0.8);
  CHECK_THROWS_WITH(PretrainNeural(robot, {{"high", {}}}, NeuralTrainOptions{}, nullptr),
                    Catch::Contains("style 'high' has no labelled pairs"));
}

TEST_CASE("A head-only fine-tune from a body keeps its hidden layers and learns a new style") {
  const auto robot = Robot();
  std::mt19937_64 rng(9);
  const NeuralBody body = HighLowBody(robot, &rng);
  const auto mid = [](const WaypointStates& s) { return 20 * std::abs(Height(s) - 0.3); };
  const auto train = DrawPairs(mid, 3, 64, *robot, &rng);
  const auto test = DrawPairs(mid, 1e6, 300, *robot, &rng);
  NeuralTrainOptions o;
  o.steps = 600;
  FitReport rep;
  const NeuralCost head = FitNeuralFrom(body, robot, train, o, &rep);
  const Mlp& m = head.mlp();
  REQUIRE(m.sizes() == std::vector<int>{21, 42, 21, 21});
  for (int l = 0; l < 2; ++l) {
    CHECK(m.W()[l] == body.net.W()[l]);
    CHECK(m.b()[l] == body.net.b()[l]);
  }
  CHECK(head.input_mean() == body.input_mean);
  CHECK(head.input_scale() == body.input_scale);
  const double acc =
      PreferenceAccuracy([&](const WaypointStates& s) { return head.Value(s); }, test);
  INFO(rep.Describe() << "; held-out accuracy " << acc);
  CHECK(acc >= 0.7);  // height features carry over to a V shape in height
  // fine_tune all moves the hidden layers too.
  o.fine_tune = "all";
  const NeuralCost all = FitNeuralFrom(body, robot, train, o, nullptr);
  CHECK((all.mlp().W()[0] - body.net.W()[0]).cwiseAbs().maxCoeff() > 1e-4);
  // A body that does not fit the options.
  NeuralTrainOptions bad;
  bad.inputs = "motion";
  CHECK_THROWS_WITH(
      FitNeuralFrom(body, robot, train, bad, nullptr),
      Catch::Contains(
          "neural.pretrained: the body reads the 'paper' inputs; neural.inputs is 'motion'"));
  bad = NeuralTrainOptions{};
  bad.context = 3;
  CHECK_THROWS_WITH(FitNeuralFrom(body, robot, train, bad, nullptr),
                    Catch::Contains("neural.context is 3"));
  bad = NeuralTrainOptions{};
  bad.differences = true;
  CHECK_THROWS_WITH(FitNeuralFrom(body, robot, train, bad, nullptr),
                    Catch::Contains("neural.differences must be false"));
}

TEST_CASE("A body file round-trips and bad body files name the file and field") {
  const auto robot = Robot();
  std::mt19937_64 rng(3);
  const NeuralBody body = HighLowBody(robot, &rng);
  const std::string dir = FreshDir("pretrain_body");
  const std::string path = dir + "/body.json";
  WriteNeuralBody(body, path, {{"note", "test"}});
  const NeuralBody back = ReadNeuralBody(path);
  CHECK(back.net.params() == body.net.params());
  CHECK(back.net.sizes() == body.net.sizes());
  CHECK(back.styles == body.styles);
  CHECK(back.input_mean == body.input_mean);
  CHECK(back.input_scale == body.input_scale);
  CHECK(back.outputs == 21);
  CHECK(back.inputs == "paper");
  const nlohmann::json good = nlohmann::json::parse(Slurp(path));
  const auto fails = [&](const std::function<void(nlohmann::json&)>& edit,
                         const std::string& what) {
    nlohmann::json j = good;
    edit(j);
    const std::string bad = dir + "/bad.json";
    WriteFileAtomic(bad, j.dump());
    CHECK_THROWS_WITH(ReadNeuralBody(bad), Catch::Contains(bad) && Catch::Contains(what));
  };
  fails([](nlohmann::json& j) { j.erase("format"); }, "format: expected \"stylecost-neural-body\"");
  fails([](nlohmann::json& j) { j["params"].erase(0); }, "params: expected");
  fails([](nlohmann::json& j) { j["outputs"] = 20; }, "outputs: expected the outputs per style");
  fails([](nlohmann::json& j) { j["input_set"] = "magic"; }, "input_set: expected");
  fails([](nlohmann::json& j) { j["input_scale"][0] = -1; }, "input_scale: expected positive");
  fails([](nlohmann::json& j) { j["layers"] = {21}; }, "layers: expected at least 3");
}

TEST_CASE("Label logs become each style's pairs of tracked motions") {
  const auto model = Model();
  auto planner = std::make_shared<Planner>(model->world(), PlannerOptions{});
  const Trajectory x0 = CarrySsdPlan(*model, planner.get());
  std::mt19937_64 rng(4);
  const auto vars = Variations(x0.waypoints, 2, planner.get(), QueryOptions{}, &rng);
  const auto wp = [](const Eigen::MatrixXd& x) {
    nlohmann::json out = nlohmann::json::array();
    for (int t = 0; t < x.cols(); ++t)
      out.push_back(std::vector<double>(x.col(t).data(), x.col(t).data() + x.rows()));
    return out;
  };
  const std::string dir = FreshDir("pretrain_logs");
  const std::string log = dir + "/happy_neural.jsonl";
  const auto line = [&](int q, const std::string& style, const Eigen::MatrixXd& a,
                        const Eigen::MatrixXd& b, const char* choice) {
    return nlohmann::json{{"query", q},
                          {"style", style},
                          {"task", "carry"},
                          {"choice", choice},
                          {"duration_s", 3.0},
                          {"a_waypoints_rad", wp(a)},
                          {"b_waypoints_rad", wp(b)}}
        .dump();
  };
  {
    std::ofstream out(log);
    out << line(0, "happy", x0.waypoints, vars[0], "A") << "\n"
        << line(1, "sad", vars[0], vars[1], "B") << "\n"
        << nlohmann::json{{"query", 2}, {"style", "happy"}, {"choice", "tie"}}.dump() << "\n"
        << line(3, "happy", vars[1], x0.waypoints, "tie") << "\n"
        << "{\"query\": 4, \"choi";  // a line being written right now
  }
  const auto size = fs::file_size(log);
  const LoggedPairs got = LoggedStylePairs({log}, {});
  CHECK(fs::file_size(log) == size);  // read as it stands: another run may be writing it
  REQUIRE(got.styles.size() == 2);
  CHECK(got.styles[0].first == "happy");
  CHECK(got.styles[1].first == "sad");
  REQUIRE(got.styles[0].second.size() == 2);
  CHECK(got.styles[0].second[1].choice == Choice::kTie);
  CHECK(got.skipped == 1);
  REQUIRE(got.robot);
  CHECK(got.robot->dof() == 7);
  const WaypointStates want =
      TrackedStates(Execute(*model, Trajectory{vars[0], 3.0}), model->world().robot.base_position);
  CHECK(got.styles[0].second[0].b.position.isApprox(want.position, 1e-12));
  CHECK(LoggedStylePairs({log}, {"sad"}).styles.size() == 1);
  CHECK_THROWS_WITH(LoggedStylePairs({log}, {"hesitant"}),
                    Catch::Contains("no answered query of style 'hesitant'"));
  // A line whose motions do not fit the task's arm names the log, its line and the field.
  const std::string bad = dir + "/bad.jsonl";
  {
    std::ofstream out(bad);
    out << line(0, "happy", x0.waypoints.topRows(6), vars[0], "A") << "\n";
  }
  CHECK_THROWS_WITH(LoggedStylePairs({bad}, {}),
                    Catch::Contains(bad + ":1: a_waypoints_rad[0]: expected 7 joint angles"));
  {
    nlohmann::json j = nlohmann::json::parse(line(0, "happy", x0.waypoints, vars[0], "A"));
    j["task"] = "no_such_task";
    std::ofstream out(bad);
    out << j.dump() << "\n";
  }
  CHECK_THROWS_WITH(LoggedStylePairs({bad}, {}), Catch::Contains(bad + ":1: "));
}
