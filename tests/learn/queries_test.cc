// learn/queries: smooth perturbations and retimed variations of a plan.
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

TEST_CASE("Perturbations are smooth, keep the endpoints, have the norm, variations stay valid") {
  std::mt19937_64 rng(4);
  for (int T : {5, 10, 25}) {
    for (int k = 0; k < 20; ++k) {
      const Eigen::MatrixXd d = SmoothPerturbation(7, T, 0.6, &rng);
      CHECK(d.norm() == Approx(0.6));
      CHECK(d.col(0).norm() == 0);
      CHECK(d.col(T - 1).norm() == 0);
      // Second differences: a single-waypoint move of the same norm has |d2| = 2 * 0.6 at the
      // waypoint; the smoothed one spreads it (A^-1 of a spike is a tent).
      double d2 = 0;
      for (int t = 1; t + 1 < T; ++t)
        d2 = std::max(d2, (d.col(t + 1) - 2 * d.col(t) + d.col(t - 1)).norm());
      CHECK(d2 < (T < 10 ? 0.6 : 0.45) * 2 * 0.6);
    }
  }
  const auto model = Model();
  Planner planner(model->world(), PlannerOptions{});
  const Trajectory x0 = CarrySsdPlan(*model, &planner);
  QueryOptions qo;
  int redraws = 0;
  const auto vars = Variations(x0.waypoints, 6, &planner, qo, &rng, &redraws);
  REQUIRE(vars.size() == 6);
  for (const auto& v : vars) {
    CHECK((v - x0.waypoints).norm() == Approx(qo.norm));
    CHECK((v.col(0) - x0.waypoints.col(0)).norm() == 0);
    const PathCheck c = planner.CheckPath(v, 0.01);
    CHECK(c.min_clearance >= qo.clearance);
    CHECK(c.max_limit_violation <= 0);
    CHECK(CheckPathWithMujoco(*model, v, 50).colliding_points == 0);
  }
}

TEST_CASE("Retimed variations keep the path and its ends and vary the speed step by step") {
  std::mt19937_64 rng(7);
  const int T = 10;
  // A straight line in joint space at constant speed: a retiming keeps every waypoint on it, in
  // order (monotone phase), and makes the steps unequal.
  Eigen::VectorXd a = Eigen::VectorXd::Zero(7), b = Eigen::VectorXd::LinSpaced(7, 0.2, 1.4);
  Eigen::MatrixXd line(7, T);
  for (int t = 0; t < T; ++t) line.col(t) = a + (b - a) * t / (T - 1.0);
  double widest = 0;
  for (int k = 0; k < 20; ++k) {
    const Eigen::MatrixXd r = Retime(line, 0.6, &rng);
    CHECK((r.col(0) - line.col(0)).norm() == 0);
    CHECK((r.col(T - 1) - line.col(T - 1)).norm() == 0);
    double lo = 1e9, hi = 0;
    for (int t = 1; t < T; ++t) {
      const Eigen::VectorXd step = r.col(t) - r.col(t - 1);
      // Along the line, forwards (the spline through collinear points stays on the line).
      CHECK(step.dot(b - a) > 0);
      CHECK((step - step.dot(b - a) / (b - a).squaredNorm() * (b - a)).norm() < 1e-9);
      lo = std::min(lo, step.norm());
      hi = std::max(hi, step.norm());
    }
    widest = std::max(widest, hi / lo);
  }
  CHECK(widest > 1.5);
  CHECK_THROWS(Retime(line, 1.0, &rng));
  // Variations: without retiming (the paper's pools, or retime 0) the draws are unchanged; with
  // retime 1 every variation is retimed and still valid.
  const auto model = Model();
  Planner planner(model->world(), PlannerOptions{});
  const Trajectory x0 = CarrySsdPlan(*model, &planner);
  // The paper's variations are `norm` in size, an active pool's `pool_norm`; the same draws
  // otherwise (the direction and waypoint come first from the stream).
  QueryOptions qo;
  REQUIRE(qo.pool_norm != qo.norm);
  std::mt19937_64 r1(3), r2(3), r3(3), r4(3);
  const auto plain = Variations(x0.waypoints, 4, &planner, qo, &r1);
  for (const auto& v : plain) CHECK(std::abs((v - x0.waypoints).norm() - qo.norm) < 1e-9);
  qo.retime = 0;
  const auto wide = Variations(x0.waypoints, 4, &planner, qo, &r4, nullptr, true);
  for (const auto& v : wide) CHECK(std::abs((v - x0.waypoints).norm() - qo.pool_norm) < 1e-9);
  qo.pool_norm = qo.norm;
  const auto none = Variations(x0.waypoints, 4, &planner, qo, &r2, nullptr, true);
  REQUIRE(plain.size() == none.size());
  for (size_t i = 0; i < plain.size(); ++i) CHECK((plain[i] - none[i]).norm() == 0);
  qo.retime = 1;
  const auto timed = Variations(x0.waypoints, 6, &planner, qo, &r3, nullptr, true);
  REQUIRE(timed.size() == 6);
  int off_norm = 0;
  for (const auto& v : timed) {
    off_norm += std::abs((v - x0.waypoints).norm() - qo.norm) > 1e-3;
    CHECK((v.col(0) - x0.waypoints.col(0)).norm() == 0);
    CHECK((v.col(9) - x0.waypoints.col(9)).norm() == 0);
    const PathCheck c = planner.CheckPath(v, 0.01);
    CHECK(c.min_clearance >= qo.clearance);
    CHECK(c.max_limit_violation <= 0);
  }
  CHECK(off_norm >= 5);  // a retimed perturbation no longer has exactly the norm
}

TEST_CASE("Query pairs: (x0, x'1), (x'1, x'2), (x0, x'3), (x'3, x'4), ...") {
  const auto p = QueryPairs(5);
  REQUIRE(p.size() == 5);
  const std::vector<std::pair<int, int>> want{{0, 1}, {1, 2}, {0, 3}, {3, 4}, {0, 5}};
  CHECK(p == want);
  CHECK(QueryPairs(0).empty());
}

TEST_CASE("A batch skips an instance with no collision-free variation and says so") {
  const auto scenes = LoadTrainingScenes({"carry", "place", "handover"}, {}, PlannerOptions{});
  // Each instance's endpoint clearance (m): no variation (endpoints fixed) can be clearer.
  auto ends = [](const TrainItem& it) {
    double c = 1e9;
    for (const Eigen::VectorXd& q : {it.inst->start, it.inst->goal}) {
      Eigen::MatrixXd x(q.size(), 2);
      x << q, q;
      c = std::min(c, it.scene->planner->CheckPath(x, 0.01).min_clearance);
    }
    return c;
  };
  std::vector<TrainItem> all;
  for (const TrainingScene& sc : scenes)
    for (const Instance& in : sc.train) all.push_back({&sc, &in});
  std::sort(all.begin(), all.end(),
            [&](const TrainItem& a, const TrainItem& b) { return ends(a) < ends(b); });
  const std::vector<TrainItem> items{all.front(), all.back()};  // the tightest, the clearest
  const double c0 = ends(items[0]), c1 = ends(items[1]);
  INFO("endpoint clearances " << c0 << ", " << c1 << " m");
  REQUIRE(c1 - c0 > 0.01);
  TrainConfig o;
  o.style = "happy";
  o.queries.clearance = 0.5 * (c0 + c1);  // the first instance cannot have a variation
  const std::vector<LabeledPair> none;
  const auto robot = std::make_shared<RobotModel>(items[1].scene->model->world().robot);
  std::mt19937_64 rng(3);
  BatchLog log;
  const BatchPlan p = MakeBatch({o, items, 0, nullptr, none, robot, 4}, &rng, &log);
  REQUIRE(!p.pool.empty());
  for (const PoolMotion& m : p.pool) CHECK(m.item == &items[1]);
  CHECK_THAT(log.plan_status, Catch::Contains("no collision-free variation: skipped"));
  // None anywhere: the error names the instances tried and the option to lower.
  o.queries.clearance = 10;
  BatchLog log2;
  CHECK_THROWS_WITH(MakeBatch({o, items, 0, nullptr, none, robot, 4}, &rng, &log2),
                    Catch::Contains("no collision-free variation found on any of the 2 training "
                                    "instances") &&
                        Catch::Contains("queries.pool_norm") &&
                        Catch::Contains("queries.clearance"));
}
