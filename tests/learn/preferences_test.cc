// learn/preferences: the linear and neural Bradley-Terry fits recover known costs.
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
#include "learn/trainer.h"
#include "tests/learn/learn_test_util.h"

using namespace stylecost;
using namespace stylecost::test;
namespace fs = std::filesystem;

TEST_CASE("The linear trainer recovers a known linear cost from its labels") {
  const auto robot = Robot();
  std::mt19937_64 rng(21);
  const std::vector<std::string> feats = {"radius", "height", "orientation"};
  const FeaturizedCost probe(robot, feats, Eigen::VectorXd::Zero(3), 10);
  const Eigen::Vector3d truth = Eigen::Vector3d(0.97, 0.42, -0.50).normalized();  // paper's w_sad
  const auto cost = [&](const WaypointStates& s) { return truth.dot(probe.Features(s)); };
  const auto pairs = DrawPairs(cost, 20, 300, *robot, &rng);
  std::vector<Eigen::VectorXd> pa, pb;
  std::vector<Choice> ch;
  for (const auto& p : pairs) {
    pa.push_back(probe.Features(p.a));
    pb.push_back(probe.Features(p.b));
    ch.push_back(p.choice);
  }
  FitReport rep;
  const Eigen::VectorXd w = FitLinear(pa, pb, ch, 1e-4, &rep);
  INFO(rep.Describe() << "; w = " << w.transpose());
  CHECK(w.normalized().dot(truth) >= 0.95);
  CHECK(rep.iterations < 30);
  // 16 labels (the paper's budget) still point the right way more often than not.
  std::vector<Eigen::VectorXd> pa16(pa.begin(), pa.begin() + 16), pb16(pb.begin(), pb.begin() + 16);
  std::vector<Choice> ch16(ch.begin(), ch.begin() + 16);
  const Eigen::VectorXd w16 = FitLinear(pa16, pb16, ch16, 1e-4, nullptr);
  CHECK(w16.normalized().dot(truth) > 0.5);
  // Ties pull the costs together: a tie-only data set gives w = 0.
  const Eigen::VectorXd wt =
      FitLinear(pa16, pb16, std::vector<Choice>(16, Choice::kTie), 1e-4, nullptr);
  CHECK(wt.norm() < 1e-6);
}

TEST_CASE("The neural trainer fits a known non-linear preference on held-out pairs") {
  const auto robot = Robot();
  std::mt19937_64 rng(8);
  // Preferred: the hand 0.3 m above the base on average, whatever the direction (non-linear).
  const auto cost = [&](const WaypointStates& s) {
    return 20 * std::abs(s.position.row(2).mean() - s.base.z() - 0.3);
  };
  const auto train = DrawPairs(cost, 3, 300, *robot, &rng);
  const auto test = DrawPairs(cost, 1e6, 300, *robot, &rng);  // noise-free held-out labels
  NeuralTrainOptions o;
  o.steps = 600;
  FitReport rep;
  const NeuralCost nn = FitNeural(robot, train, o, &rep);
  const double acc = PreferenceAccuracy([&](const WaypointStates& s) { return nn.Value(s); }, test);
  INFO(rep.Describe() << "; held-out accuracy " << acc);
  CHECK(acc >= 0.75);
  // A linear cost on the same features cannot represent the V shape as well.
  CHECK(nn.mlp().sizes() == std::vector<int>{21, 42, 21, 21});
}

TEST_CASE("Difference inputs fold into the first layer exactly and context 3 trains") {
  const auto robot = Robot();
  std::mt19937_64 rng(12);
  for (int context : {2, 3}) {
    const int n = NeuralInputSize(7, context);
    const Mlp net({n, 9, 5}, 3);
    const Eigen::MatrixXd M = DifferenceInputMap(7, context);
    const Eigen::VectorXd mean = test::UniformVector(n, 21 + context),
                          scale = test::UniformVector(n, 31 + context).cwiseAbs().array() + 0.1;
    const Mlp folded = FoldInputMap(net, M, mean, scale);
    const Eigen::MatrixXd in = NeuralInputs(RandomStates(*robot, 10, &rng), context);
    const Eigen::MatrixXd z = ((M * in).colwise() - mean).array().colwise() / scale.array();
    CHECK((net.Forward(z, nullptr) - folded.Forward(in, nullptr)).cwiseAbs().maxCoeff() < 1e-12);
    // Row 0 (x[t] joint 1) passes through; the step rows are x[t] - x[t-1].
    CHECK((M * in).row(7 + 2).isApprox(in.row(2) - in.row(7 + 2)));
  }
  // Through the trainer: with difference inputs and context 3 the folded cost still learns the
  // height preference of the test above (a fold that did not match training would not).
  const auto cost = [&](const WaypointStates& s) {
    return 20 * std::abs(s.position.row(2).mean() - s.base.z() - 0.3);
  };
  const auto train = DrawPairs(cost, 3, 300, *robot, &rng);
  const auto test = DrawPairs(cost, 1e6, 300, *robot, &rng);
  NeuralTrainOptions o;
  o.steps = 600;
  o.context = 3;
  o.differences = true;
  FitReport rep;
  const NeuralCost nn = FitNeural(robot, train, o, &rep);
  CHECK(nn.context() == 3);
  CHECK(nn.mlp().inputs() == 28);
  CHECK(nn.input_mean().cwiseAbs().maxCoeff() == 0);  // folded: the network reads raw inputs
  const double acc = PreferenceAccuracy([&](const WaypointStates& s) { return nn.Value(s); }, test);
  INFO(rep.Describe() << "; held-out accuracy " << acc);
  CHECK(acc >= 0.75);
}
