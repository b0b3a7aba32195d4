// The planner on a shipped scene's world file (no MuJoCo, no task files).
#include "core/planning/optimizer.h"

#include <catch2/catch.hpp>

#include "core/planning/trajectory_nlp.h"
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

TEST_CASE("The stall rule stops only a feasible settled objective at the final barrier") {
  StallRule::Options o;
  o.iterations = 3;
  o.rel_tol = 1e-4;
  const double mu = 1e-4;
  StallRule rule(o);
  // Flat but infeasible (beyond window_tol, then only beyond feasible_tol): never a stop.
  for (int k = 0; k < 10; ++k) CHECK_FALSE(rule.Stop(5.0, 1e-2, mu));
  CHECK_FALSE(rule.Stop(5.0, 0, mu));
  CHECK_FALSE(rule.Stop(5.0 + 1e-4, 5e-4, mu));
  CHECK_FALSE(rule.Stop(5.0 - 1e-4, 5e-4, mu));  // settled (range 2e-4 < 5e-4), not feasible
  CHECK(rule.Stop(5.0 + 2e-4, 0, mu));           // feasible, the last 3 within 3e-4 of 5, turning
  CHECK(rule.stalled());
  // Creeping one way within the spread (a linearly converging solve): never.
  StallRule creep(o);
  for (int k = 0; k < 20; ++k) CHECK_FALSE(creep.Stop(0.7128 + 1e-5 * k, 0, mu));
  // Still descending (1e-3 a step at f = 1): never; a larger barrier parameter: never.
  StallRule down(o);
  for (int k = 0; k < 20; ++k) CHECK_FALSE(down.Stop(1.0 - 1e-3 * k, 0, mu));
  StallRule barrier(o);
  for (int k = 0; k < 20; ++k) CHECK_FALSE(barrier.Stop(1.0, 0, 1e-2));
  // Oscillating with full steps (the featurized hesitant cost on a handover): never.
  StallRule osc(o);
  for (int k = 0; k < 20; ++k) CHECK_FALSE(osc.Stop(k % 2 ? 0.80 : 1.15, 0, mu));
  // A change of the barrier parameter or a restoration phase starts the window again.
  StallRule again(o);
  CHECK_FALSE(again.Stop(1.0, 0, mu));
  CHECK_FALSE(again.Stop(1.0, 0, mu));
  again.Reset();
  CHECK_FALSE(again.Stop(1.0, 0, mu));
  CHECK_FALSE(again.Stop(1.0, 0, 1e-5));
  CHECK_FALSE(again.Stop(1.0, 0, 1e-5));
  CHECK(again.Stop(1.0, 0, 1e-5));
  // 0 iterations: never.
  StallRule off{StallRule::Options{}};
  for (int k = 0; k < 100; ++k) CHECK_FALSE(off.Stop(1.0, 0, mu));
  CHECK_FALSE(off.stalled());
}
