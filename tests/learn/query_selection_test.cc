// learn/query_selection and the strategies' registry: information gain, disagreement.
#include "learn/query_selection.h"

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
#include "learn/trainer.h"
#include "tests/learn/learn_test_util.h"

using namespace stylecost;
using namespace stylecost::test;
namespace fs = std::filesystem;

namespace {

// Members w_s = 40 (cos a_s, sin a_s) over a half circle; P(A | s) of a difference d.
Eigen::MatrixXd MemberP(const std::vector<Eigen::Vector2d>& d) {
  const int S = 72;
  Eigen::MatrixXd P(d.size(), S);
  for (int s = 0; s < S; ++s) {
    const double a = -M_PI / 2 + M_PI * (s + 0.5) / S;
    const Eigen::Vector2d w = 40 * Eigen::Vector2d(std::cos(a), std::sin(a));
    for (size_t i = 0; i < d.size(); ++i) P(i, s) = 1 / (1 + std::exp(-w.dot(d[i])));
  }
  return P;
}

// A difference that splits the members at angle theta (rad).
Eigen::Vector2d Splitting(double theta, double scale = 0.2) {
  return scale * Eigen::Vector2d(-std::sin(theta), std::cos(theta));
}

}  // namespace

TEST_CASE("Information gain picks the informative pair, and a batch has no near-duplicates") {
  // One informative pair among near-duplicates of an uninformative one (every member agrees on
  // it) and a tiny one (a coin flip for every member).
  std::vector<Eigen::Vector2d> d;
  for (int i = 0; i < 6; ++i) d.push_back(Eigen::Vector2d(0.2 + 1e-4 * i, 1e-4 * i));
  d.push_back(Eigen::Vector2d(1e-3, 0));
  d.push_back(Splitting(0.1));  // index 7
  std::vector<double> gains;
  CHECK(GreedyInformationBatch(MemberP(d), 1, &gains) == std::vector<int>{7});
  CHECK(gains[0] > 0.5);
  CHECK(JointInformation(MemberP(d), {0}) < 0.2 * gains[0]);
  CHECK(JointInformation(MemberP(d), {6}) < 1e-3);
  // Four informative directions, each with a near-copy: a batch of 4 takes one of each.
  const std::vector<double> angles{-1.0, -0.35, 0.35, 1.0};
  std::vector<Eigen::Vector2d> pool;
  for (double a : angles) {
    pool.push_back(Splitting(a));
    pool.push_back(Splitting(a + 1e-3) * 1.001);
  }
  const Eigen::MatrixXd P = MemberP(pool);
  const std::vector<int> batch = GreedyInformationBatch(P, 4, &gains);
  REQUIRE(batch.size() == 4);
  std::vector<int> direction;
  for (int i : batch) direction.push_back(i / 2);
  std::sort(direction.begin(), direction.end());
  CHECK(direction == std::vector<int>{0, 1, 2, 3});
  // A near-copy adds little once its twin is asked; the gains add up to the joint information.
  const double alone = JointInformation(P, {0});
  CHECK(JointInformation(P, {0, 1}) - alone < 0.5 * (JointInformation(P, {0, 4}) - alone));
  CHECK(JointInformation(P, batch) == Approx(gains[0] + gains[1] + gains[2] + gains[3]));
  for (size_t j = 1; j < gains.size(); ++j) CHECK(gains[j] <= gains[j - 1] + 1e-9);
}

TEST_CASE("Ensemble disagreement is zero for identical members and positive otherwise") {
  CHECK(Disagreement(Eigen::VectorXd::Constant(5, 0.3)) == Approx(0).margin(1e-12));
  CHECK(Disagreement(Eigen::VectorXd::Constant(5, 0.5)) == Approx(0).margin(1e-12));
  const Eigen::Vector4d split(0.05, 0.95, 0.1, 0.9);
  CHECK(Disagreement(split) > 0.4);
  CHECK(Disagreement(Eigen::Vector2d(0.45, 0.55)) > 0);
  CHECK(Disagreement(Eigen::Vector2d(0.45, 0.55)) < Disagreement(split));
  // The one-pair information is the disagreement.
  Eigen::MatrixXd P = split.transpose();
  CHECK(JointInformation(P, {0}) == Approx(Disagreement(split)));
}

TEST_CASE("Query strategies are found by name in their registry") {
  const std::vector<std::string> names = QueryStrategyNames();
  CHECK(names == std::vector<std::string>{"random", "information_gain", "disagreement"});
  for (const std::string& n : names) CHECK(FindQueryStrategy(n)->name() == n);
  CHECK_FALSE(FindQueryStrategy("magic"));
  CHECK_FALSE(FindQueryStrategy("random")->needs_pool());
  CHECK(FindQueryStrategy("information_gain")->needs_pool());
  CHECK(FindQueryStrategy("disagreement")->committee());
  CHECK_FALSE(FindQueryStrategy("information_gain")->committee());
}
