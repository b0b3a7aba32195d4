// The planner on a shipped scene's world file (no MuJoCo, no task files).
#include "core/planning/optimizer.h"

#include <catch2/catch.hpp>

#include "tests/core/core_test_util.h"

using namespace stylecost;

using test::Ssd;

TEST_CASE("A start in collision or outside the limits is reported before solving") {
  const auto model = test::World("carry");
  Planner planner(model->world(), {});
  const WeightedSumCost cost = Ssd();
  Eigen::VectorXd inside_vase(7);
  inside_vase << 0, 0.6, 0, 1.6, 0, 0.9, 0;  // home: the hand is in the vase in this scene
  const Eigen::VectorXd goal = model->world().robot.home + Eigen::VectorXd::Constant(7, 0.2);
  SolveResult r = planner.Plan(cost, inside_vase, goal, 10, 3, "carry/bad", nullptr);
  CHECK(r.status == SolveStatus::kInvalidInput);
  CHECK(r.iterations == 0);
  CHECK_THAT(r.message, Catch::Contains("carry/bad: start configuration is in collision") &&
                            Catch::Contains("of body hand / vase of body world"));
  Eigen::VectorXd out = goal;
  out[1] = 3.0;
  r = planner.Plan(cost, out, goal, 10, 3, "carry/limits", nullptr);
  CHECK(r.status == SolveStatus::kInvalidInput);
  CHECK_THAT(r.message, Catch::Contains("carry/limits: start: joint j2 = 3 rad is outside"));
}
