// learn/kinds/trajectory and the neural cost's motion inputs: on a synthetic pool whose
// preference depends only on pauses relative to each motion's own peak speed, the trajectory
// kind learns it from 64 noise-free labels where the paper's per-step inputs cannot (and the
// motion inputs help the network); the trajectory kind's files round-trip and refuse bad fields.
#include "learn/kinds/trajectory.h"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/interpolation.h"
#include "learn/kinds/neural.h"
#include "learn/style_cost.h"
#include "learn/train_config.h"
#include "tests/learn/learn_test_util.h"

using namespace stylecost;
using namespace stylecost::test;

namespace {

// A motion from a to b whose progress along the straight joint path has pauses: the T - 1
// steps of progress are random, some set to 0, and the whole motion is scaled to a random
// fraction of the path (so absolute speeds vary 3x: only speed relative to the peak says which
// motion pauses).
Eigen::MatrixXd PausingMotion(const RobotModel& r, int T, std::mt19937_64* rng) {
  std::normal_distribution<double> n(0, 0.4);
  std::uniform_real_distribution<double> u(0, 1);
  Eigen::VectorXd a(r.dof()), b(r.dof());
  for (int j = 0; j < r.dof(); ++j) {
    a[j] = r.home[j] + n(*rng);
    b[j] = r.home[j] + n(*rng);
  }
  std::vector<double> step(T - 1);
  double total = 0;
  const double pause_rate = u(*rng) * 0.3;
  for (double& s : step) {
    s = u(*rng) < pause_rate ? 0.0 : 0.3 + u(*rng);
    total += s;
  }
  if (total == 0) step[T / 2] = total = 1;
  const double reach = 0.3 + 0.7 * u(*rng);
  Eigen::MatrixXd x(r.dof(), T);
  double done = 0;
  x.col(0) = a;
  for (int t = 1; t < T; ++t) {
    done += step[t - 1] / total;
    x.col(t) = a + reach * done * (b - a);
  }
  return x;
}

// The preference: the fraction of the middle 80% of the time the hand moves below 15% of its
// own peak speed, from the executed path (the joints' spline through forward kinematics at 400
// samples: an independent computation, not the costs' hand-position spline).
double PauseFraction(const RobotModel& r, const Eigen::MatrixXd& x) {
  const int n = 400;
  std::vector<double> speed(n);
  auto hand = [&](double tau) {
    const Eigen::MatrixXd q = PathPoint(x, tau);
    return Eigen::Vector3d(KinematicStates(r, q).position.col(0));
  };
  Eigen::Vector3d prev = hand(0);
  for (int i = 1; i <= n; ++i) {
    const Eigen::Vector3d p = hand((x.cols() - 1) * i / double(n));
    speed[i - 1] = (p - prev).norm();
    prev = p;
  }
  const double peak = *std::max_element(speed.begin(), speed.end());
  int mid = 0, slow = 0;
  for (int i = 0; i < n; ++i) {
    const double s = (i + 0.5) / n;
    if (s < 0.1 || s > 0.9) continue;
    ++mid;
    slow += speed[i] < 0.15 * peak;
  }
  return slow / double(mid);
}

struct Pool {
  std::vector<WaypointStates> states;
  std::vector<double> score;  // lower preferred: -pause fraction (the hesitant one wins)
};
Pool MakePool(const RobotModel& r, int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  Pool p;
  while (static_cast<int>(p.states.size()) < n) {
    const Eigen::MatrixXd x = PausingMotion(r, 10, &rng);
    p.states.push_back(KinematicStates(r, x));
    p.score.push_back(-PauseFraction(r, x));
  }
  return p;
}

std::vector<LabeledPair> Pairs(const Pool& p, int n, std::mt19937_64* rng, bool skip_ties) {
  std::uniform_int_distribution<int> pick(0, static_cast<int>(p.states.size()) - 1);
  std::vector<LabeledPair> out;
  while (static_cast<int>(out.size()) < n) {
    const int i = pick(*rng), j = pick(*rng);
    if (i == j || (skip_ties && std::abs(p.score[i] - p.score[j]) < 1e-9)) continue;
    out.push_back({p.states[i], p.states[j],
                   p.score[i] < p.score[j]   ? Choice::kA
                   : p.score[i] > p.score[j] ? Choice::kB
                                             : Choice::kTie});
  }
  return out;
}

}  // namespace

TEST_CASE(
    "Pauses relative to the motion's peak: motion inputs and the trajectory kind learn them") {
  const auto robot = Robot();
  const Pool train = MakePool(*robot, 200, 1), test = MakePool(*robot, 200, 2);
  std::mt19937_64 rng(3);
  const std::vector<LabeledPair> labels = Pairs(train, 64, &rng, true);
  const std::vector<LabeledPair> held = Pairs(test, 300, &rng, true);
  int pausing = 0;
  for (double s : train.score) pausing += s < -0.05;
  INFO(pausing << " of 200 motions pause");
  REQUIRE(pausing > 30);  // the pool has pausing motions and smooth ones
  REQUIRE(pausing < 170);
  auto accuracy = [&](const std::string& kind, const std::string& inputs) {
    TrainConfig c;
    c.style = "hesitant";
    c.kind = kind;
    c.model_seed = 11;
    if (!inputs.empty()) NeuralOptions(c).inputs = inputs;
    FitReport report;
    const StyleCost sc = FindCostKind(kind)->Fit({c, robot, labels, 5}, &report);
    const double acc =
        PreferenceAccuracy([&](const WaypointStates& s) { return sc.Score(s); }, held);
    INFO(kind << " " << inputs << ": training " << report.accuracy << ", held out " << acc);
    return acc;
  };
  const double paper = accuracy("neural", "paper");
  const double motion = accuracy("neural", "motion");
  const double trajectory = accuracy("trajectory", "");
  INFO("held-out accuracy: paper inputs " << paper << ", motion inputs " << motion
                                          << ", trajectory kind " << trajectory);
  // Measured (this pool, these seeds): paper 0.49, motion 0.74, trajectory 0.95. The motion
  // inputs help a per-step network but 64 labels leave it short of the trajectory kind (its
  // 36 inputs, 28 of them not about pace, overfit: training accuracy 1.0).
  CHECK(paper < 0.7);
  CHECK(motion > paper + 0.15);
  CHECK(trajectory >= 0.9);
}

TEST_CASE("Trajectory cost files round-trip and refuse bad fields") {
  const auto robot = Robot();
  std::mt19937_64 rng(4);
  const Pool pool = MakePool(*robot, 40, 6);
  const std::vector<LabeledPair> labels = Pairs(pool, 16, &rng, true);
  TrainConfig c;
  c.style = "hesitant";
  c.kind = "trajectory";
  const StyleCost sc = FindCostKind("trajectory")->Fit({c, robot, labels, 5}, nullptr);
  REQUIRE(sc.kind_name() == "trajectory");
  REQUIRE(sc.model->Weights());
  CHECK(sc.model->Weights()->labels == MotionDescriptorNames());
  CHECK(sc.model->MemberCosts({pool.states[0], pool.states[1]}).cols() ==
        TrajectoryOptions(c).posterior.samples);
  const std::string dir = test::TempDir("stylecost_trajectory_kind").string();
  const std::string path = dir + "/t.cost.json";
  SaveStyleCost(path, sc, robot->joint_names);
  const StyleCost back = LoadStyleCost(path, robot);
  for (int i = 0; i < 5; ++i) CHECK(back.Score(pool.states[i]) == Approx(sc.Score(pool.states[i])));
  nlohmann::json j = nlohmann::json::parse(std::ifstream(path));
  j["descriptor_scale"][3] = -1;
  std::ofstream(dir + "/bad.cost.json") << j.dump();
  CHECK_THROWS_WITH(LoadStyleCost(dir + "/bad.cost.json", robot),
                    Catch::Contains("bad.cost.json: descriptor_scale: expected positive numbers"));
  j = nlohmann::json::parse(std::ifstream(path));
  j["descriptors"][0] = "pause";
  std::ofstream(dir + "/old.cost.json") << j.dump();
  CHECK_THROWS_WITH(LoadStyleCost(dir + "/old.cost.json", robot),
                    Catch::Contains("descriptors: expected this version's descriptors"));
  // A neural file with an unknown input set.
  c.kind = "neural";
  NeuralOptions(c).steps = 5;
  const StyleCost nn = FindCostKind("neural")->Fit({c, robot, labels, 5}, nullptr);
  SaveStyleCost(dir + "/n.cost.json", nn, robot->joint_names);
  j = nlohmann::json::parse(std::ifstream(dir + "/n.cost.json"));
  CHECK(j["input_set"] == "paper");
  j["input_set"] = "magic";
  std::ofstream(dir + "/n_bad.cost.json") << j.dump();
  CHECK_THROWS_WITH(LoadStyleCost(dir + "/n_bad.cost.json", robot),
                    Catch::Contains("input_set: expected \"paper\" or \"motion\""));
}
