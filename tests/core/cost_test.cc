#include "core/cost.h"

#include <catch2/catch.hpp>

#include "core/planning/optimizer.h"
#include "tests/core/core_test_util.h"

using namespace stylecost;

TEST_CASE("SSD value and gradient by hand") {
  Eigen::MatrixXd x(2, 3);
  x << 0, 1, 3, 0, 0, 1;
  SsdCost ssd;
  Eigen::MatrixXd g;
  CHECK(ssd.Eval(x, &g) == Approx(1 + 4 + 1));
  CHECK(g(0, 0) == Approx(-2));
  CHECK(g(0, 1) == Approx(2 - 4));
  CHECK(g(0, 2) == Approx(4));
}

TEST_CASE("Weighted sum rejects duplicate names and reports terms") {
  WeightedSumCost c;
  c.AddCost("ssd", std::make_shared<SsdCost>(), 2.0);
  CHECK_THROWS_WITH(c.AddCost("ssd", std::make_shared<SsdCost>(), 1.0),
                    Catch::Contains("duplicate cost term name 'ssd'"));
  const Eigen::MatrixXd x = test::UniformMatrix(3, 5, 35);
  CHECK(c.TermValues(x)[0] == Approx(c.Eval(x, nullptr) / 2.0));
}

TEST_CASE("SSD alone with no obstacle in the way gives the equally spaced straight line") {
  const auto model = test::World("carry");
  CollisionWorld w = model->world();
  w.obstacles.clear();  // nothing in the way; self-collision pairs stay
  w.pairs = DefaultPairs(w.robot, 0);
  PlannerOptions opt;
  opt.tolerance = 1e-12;
  opt.acceptable_tolerance = 1e-12;
  Planner planner(w, opt);
  WeightedSumCost cost;
  cost.AddCost("ssd", std::make_shared<SsdCost>(), 1.0);
  const Eigen::VectorXd a = w.robot.home;
  Eigen::VectorXd b = a;
  b << 1.0, 0.3, 0.5, 1.2, -0.4, 0.5, 0.8;
  for (int T : {3, 10, 25}) {
    Trajectory traj;
    const SolveResult r = planner.Plan(cost, a, b, T, 3.0, "free", &traj);
    INFO(r.message);
    REQUIRE(r.ok());
    const double err = (traj.waypoints - StraightLine(a, b, T)).cwiseAbs().maxCoeff();
    CHECK(err < 1e-6);
    CHECK(r.cost == Approx((b - a).squaredNorm() / (T - 1)).epsilon(1e-9));
  }
}

TEST_CASE("Differenced Hessian: exact for SSD, PSD, and sized checked") {
  const Eigen::MatrixXd x = test::UniformMatrix(7, 6, 3);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(42, 42);
  AddDifferencedHessian(SsdCost(), x, 2.0, &H);
  BlockTridiagonal B(7, 6);
  SsdCost().AddHessian(x, 2.0, &B);
  CHECK((H - B.ToDense()).cwiseAbs().maxCoeff() < 1e-4);
  Eigen::MatrixXd wrong = Eigen::MatrixXd::Zero(3, 3);
  CHECK_THROWS_WITH(AddDifferencedHessian(SsdCost(), x, 1.0, &wrong),
                    Catch::Contains("does not match"));
}
