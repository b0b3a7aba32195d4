// core/style_features: the featurized cost's exact gradients and Hessians (the shared
// finite-difference checker), what the features measure, invariance to rotation about the base.
#include "core/style_features.h"

#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>

#include "core/gradient_check.h"
#include "core/neural_cost.h"
#include "tests/core/core_test_util.h"
#include "tests/core/style_test_util.h"

using namespace stylecost;

using stylecost::test::RandomTrajectory;
using stylecost::test::Robot;

TEST_CASE("Featurized cost: gradient and exact Hessian match finite differences") {
  const auto robot = Robot();
  std::mt19937_64 rng(11);
  for (int T : {3, 10}) {
    const std::vector<std::string> names = FeatureNames();
    Eigen::VectorXd w = test::UniformVector(FeatureDimension(names, T), T);
    const FeaturizedCost cost(robot, names, w, T, FeaturizedCost::HessianMode::kExact);
    const FeaturizedCost convex(robot, names, w, T);
    for (int k = 0; k < 5; ++k) {
      const Eigen::MatrixXd x = RandomTrajectory(*robot, T, &rng);
      const GradientCheck g = CheckCostGradient(cost, x);
      INFO("T = " << T << " gradient: " << g.Describe());
      CHECK(g.Passed(1e-6));
      const GradientCheck h = CheckCostHessian(cost, x);
      INFO("Hessian: " << h.Describe());
      CHECK(h.Passed(1e-5));
      CHECK(CheckCostGradient(convex, x).Passed(1e-6));
      // The default convex approximation is PSD, and equals the exact Hessian's blocks where
      // they are PSD already.
      BlockTridiagonal Hc(7, T), He(7, T);
      convex.AddHessian(x, 1.0, &Hc);
      cost.AddHessian(x, 1.0, &He);
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ec(Hc.ToDense());
      CHECK(ec.eigenvalues().minCoeff() > -1e-9);
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ee(He.ToDense());
      CHECK(ee.eigenvalues().minCoeff() < 0);  // the exact one is indefinite here
    }
    // Each feature alone (so that one feature's error cannot hide behind another's).
    for (const std::string& f : names) {
      const FeaturizedCost one(robot, {f}, Eigen::VectorXd::Ones(FeatureDimension({f}, T)), T,
                               FeaturizedCost::HessianMode::kExact);
      const Eigen::MatrixXd x = RandomTrajectory(*robot, T, &rng);
      INFO(f);
      CHECK(CheckCostGradient(one, x).Passed(1e-6));
      CHECK(CheckCostHessian(one, x).Passed(1e-5));
    }
  }
}

TEST_CASE("Features measure what they say") {
  const auto robot = Robot();
  Eigen::MatrixXd x(7, 3);
  x.setZero();  // straight up: the hand points up, above the base
  x.col(1) = robot->home;
  x.col(2) = robot->home;
  const WaypointStates s = KinematicStates(*robot, x);
  const FeaturizedCost c(robot, FeatureNames(),
                         Eigen::VectorXd::Zero(FeatureDimension(FeatureNames(), 3)), 3);
  const Eigen::VectorXd phi = c.Features(s);
  double r = 0, h = 0, o = 0;
  for (int t = 0; t < 3; ++t) {
    r += (s.position.col(t) - robot->base_position).head<2>().norm() / 3;
    h += (s.position(2, t) - robot->base_position.z()) / 3;
    const double z = s.direction(2, t);
    o += std::atan2(std::sqrt(1 - z * z + 0.05 * 0.05), z) / 3;  // the smoothed angle
    CHECK(std::abs(std::atan2(std::sqrt(1 - z * z + 0.05 * 0.05), z) - std::acos(z)) < 0.051);
  }
  CHECK(phi[0] == Approx(r));
  CHECK(phi[1] == Approx(h));
  CHECK(phi[2] == Approx(o));
  const double n = robot->home.norm();  // velocity, smoothed by 1e-3 rad at a standstill
  CHECK(phi[3] == Approx(std::sqrt(n * n + 1e-6) - 1e-3));
  CHECK(std::abs(phi[3] - n) < 1e-3);
  CHECK(phi[4] == Approx(0).margin(1e-12));
  CHECK(s.position(2, 0) - robot->base_position.z() == Approx(1.26).margin(0.01));
  CHECK(std::acos(s.direction(2, 0)) == Approx(0).margin(1e-6));
  CHECK(c.WeightLabels()[4] == "velocity[1]");
  CHECK_THROWS_WITH(FeaturizedCost(robot, {"radius"}, Eigen::VectorXd::Zero(2), 10),
                    Catch::Contains("2 weights for features of 1 values"));
  CHECK_THROWS_WITH(MakeFeature("speed"), Catch::Contains("unknown feature 'speed'"));
}

TEST_CASE("Rotation about the base: features unchanged, neural inputs rotate consistently") {
  const auto robot = Robot();
  std::mt19937_64 rng(5);
  const Eigen::MatrixXd x = RandomTrajectory(*robot, 10, &rng);
  const WaypointStates s = KinematicStates(*robot, x);
  const FeaturizedCost c(robot, FeatureNames(),
                         Eigen::VectorXd::Ones(FeatureDimension(FeatureNames(), 10)), 10);
  for (double theta : {0.3, -1.2, 2.5}) {
    const WaypointStates r = RotateAboutBase(s, theta);
    CHECK((c.Features(r) - c.Features(s)).cwiseAbs().maxCoeff() < 1e-12);
    // Rotating the motion equals turning joint 1 (a vertical joint through the base): the
    // rotated states are the forward kinematics of the rotated joints.
    Eigen::MatrixXd xr = x;
    xr.row(0).array() += theta;
    const WaypointStates k = KinematicStates(*robot, xr);
    CHECK((k.position - r.position).cwiseAbs().maxCoeff() < 1e-12);
    CHECK((k.direction - r.direction).cwiseAbs().maxCoeff() < 1e-12);
    CHECK((k.q - r.q).cwiseAbs().maxCoeff() == 0);
    // The neural inputs of the rotated motion differ (positions, directions and joint 1 move).
    const Eigen::MatrixXd a = NeuralInputs(s), b = NeuralInputs(r);
    CHECK((a.row(0).array() + theta - b.row(0).array()).abs().maxCoeff() < 1e-12);
    CHECK((a.middleRows(1, 6) - b.middleRows(1, 6)).cwiseAbs().maxCoeff() == 0);
    CHECK((a.middleRows(15, 2) - b.middleRows(15, 2)).cwiseAbs().maxCoeff() > 1e-3);
    CHECK((a.row(17) - b.row(17)).cwiseAbs().maxCoeff() < 1e-12);  // height unchanged
  }
}
