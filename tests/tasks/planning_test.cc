#include <algorithm>
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <tuple>

#include "core/neural_cost.h"
#include "core/planning/optimizer.h"
#include "learn/style_cost.h"
#include "learn/trainer.h"
#include "tasks/robot_file.h"
#include "tests/test_util.h"

using namespace stylecost;

using test::Ssd;

TEST_CASE("Every task instance plans collision-free (MuJoCo's own check) and within limits") {
  for (const char* name : {"carry", "place", "handover"}) {
    const Task task = LoadTask(ResolveTaskPath(name));
    const auto model = LoadScene(task.scene_path);
    const auto instances = ResolveInstances(task, model->world());
    Planner planner(model->world(), PlannerOptions{});
    const WeightedSumCost cost = Ssd();
    for (const Instance& inst : instances) {
      Trajectory traj;
      const SolveResult r =
          planner.Plan(cost, inst.start, inst.goal, task.T, task.duration, inst.name, &traj);
      INFO(name << "/" << inst.name << ": " << r.message);
      CHECK(r.ok());
      CHECK(r.check.min_clearance > 0.0);
      const MujocoPathCheck m = CheckPathWithMujoco(*model, traj.waypoints, 50);
      INFO("MuJoCo: " << m.first_contact);
      CHECK(m.colliding_points == 0);
      for (int t = 0; t < traj.num_waypoints(); ++t)
        CHECK(model->world().robot.WithinLimits(traj.waypoints.col(t), 1e-9));
      CHECK(r.check.max_limit_violation <= 1e-6);
    }
  }
}

TEST_CASE("The carry task needs collision avoidance: the straight line hits the vase") {
  const Task task = LoadTask(ResolveTaskPath("carry"));
  const auto model = LoadScene(task.scene_path);
  const auto inst = ResolveInstances(task, model->world());
  const MujocoPathCheck m =
      CheckPathWithMujoco(*model, StraightLine(inst[0].start, inst[0].goal, task.T), 50);
  CHECK(m.colliding_points > 0);
  CHECK_THAT(m.first_contact, Catch::Contains("vase"));
}

TEST_CASE("Path checks that skip far pairs find exactly what checking every pair finds") {
  int compared = 0;
  for (const char* name : {"carry", "place", "handover"}) {
    const Task task = LoadTask(ResolveTaskPath(name));
    const auto model = LoadScene(task.scene_path);
    PlannerOptions all;
    all.check_skipping = false;
    Planner skip(model->world(), PlannerOptions{}), full(model->world(), all);
    const auto inst = GenerateInstances(task, model->world(), 6, 11);
    std::mt19937_64 rng(3);
    std::normal_distribution<double> n(0, 0.3);
    for (const auto& i : inst) {
      Eigen::MatrixXd x = StraightLine(i.start, i.goal, 10);
      for (int t = 1; t < 9; ++t)
        for (int j = 0; j < x.rows(); ++j) x(j, t) += n(rng);  // bent paths
      for (double spacing : {0.01, 0.03}) {
        Eigen::VectorXd pa, pb, ja, jb;
        const PathCheck a = skip.CheckPath(x, spacing, &pa, &ja);
        const PathCheck b = full.CheckPath(x, spacing, &pb, &jb);
        CHECK(a.min_clearance == b.min_clearance);
        CHECK(a.closest_pair == b.closest_pair);
        CHECK(a.closest_phase == b.closest_phase);
        CHECK(pa == pb);
        CHECK(ja == jb);
        ++compared;
      }
    }
  }
  CHECK(compared == 36);
}

#if STYLECOST_CONDENSED_KKT
TEST_CASE("The condensed KKT solver and MUMPS plan the same trajectories") {
  int compared = 0;
  for (const char* name : {"carry", "place", "handover"}) {
    const Task task = LoadTask(ResolveTaskPath(name));
    const auto model = LoadScene(task.scene_path);
    PlannerOptions mumps;
    mumps.linear_solver = "mumps";
    REQUIRE(PlannerOptions{}.linear_solver == "condensed");
    Planner a(model->world(), PlannerOptions{}), b(model->world(), mumps);
    const WeightedSumCost cost = Ssd();
    for (const auto& i : GenerateInstances(task, model->world(), 5, 21)) {
      Trajectory ta, tb;
      const SolveResult ra = a.Plan(cost, i.start, i.goal, 10, task.duration, i.name, &ta);
      const SolveResult rb = b.Plan(cost, i.start, i.goal, 10, task.duration, i.name, &tb);
      INFO(name << "/" << i.name << ": " << ra.message << " | " << rb.message);
      REQUIRE(ra.ok());
      REQUIRE(rb.ok());
      // Same local optimum to the solver's tolerance (1e-3 scaled KKT error).
      CHECK(std::abs(ra.cost - rb.cost) <= 2e-3 * std::max(1.0, rb.cost));
      CHECK((ta.waypoints - tb.waypoints).cwiseAbs().maxCoeff() < 0.02);
      ++compared;
    }
  }
  CHECK(compared == 15);
}
#endif

TEST_CASE("Planning is deterministic") {
  const Task task = LoadTask(ResolveTaskPath("carry"));
  const auto model = LoadScene(task.scene_path);
  const auto inst = ResolveInstances(task, model->world());
  Planner p1(model->world(), {}), p2(model->world(), {});
  Trajectory a, b;
  const WeightedSumCost cost = Ssd();
  const auto ra = p1.Plan(cost, inst[0].start, inst[0].goal, 10, 3, "a", &a);
  const auto rb = p2.Plan(cost, inst[0].start, inst[0].goal, 10, 3, "b", &b);
  CHECK(ra.iterations == rb.iterations);
  CHECK((a.waypoints - b.waypoints).cwiseAbs().maxCoeff() == 0.0);
}

TEST_CASE("Damped restarts plan learned costs that undamped Ipopt gives up on") {
  // tests/data/learned_costs/README.md: two neural costs from paper.yaml runs.
  const std::string dir = std::string(STYLECOST_TEST_DATA) + "/learned_costs/";
  const std::vector<std::tuple<std::string, std::string, std::string>> cases{
      {"sad_neural_seed2.cost.json", "carry", "held_out_home_to_right"},
      {"sad_neural_seed3.cost.json", "handover", "held_out_table_to_person"}};
  for (const auto& [file, task_name, instance] : cases) {
    const Task task = LoadTask(ResolveTaskPath(task_name));
    const auto model = LoadScene(task.scene_path);
    const auto robot = std::make_shared<RobotModel>(model->world().robot);
    const StyleCost style = LoadStyleCost(dir + file, robot);
    const WeightedSumCost cost = PlanningCost(&style, 1.0);
    const auto instances = ResolveInstances(task, model->world());
    const auto it = std::find_if(instances.begin(), instances.end(),
                                 [&](const Instance& i) { return i.name == instance; });
    REQUIRE(it != instances.end());
    // Ipopt's own filter bound and no stall stop, as when these files were recorded: the
    // fallbacks are what this case checks (the next case checks the defaults' first attempt).
    PlannerOptions recorded;
    recorded.max_violation_factor = 1e4;
    recorded.stall_iterations = 0;
    PlannerOptions undamped = recorded;
    undamped.restart_damping = 0;
    undamped.continuation = false;
    undamped.long_solve = false;
    Planner plain(model->world(), undamped);
    const SolveResult r0 =
        plain.Plan(cost, it->start, it->goal, task.T, task.duration, instance, nullptr);
    INFO(file << " undamped: " << r0.message);
    CHECK(r0.status == SolveStatus::kIterationLimit);
    Planner planner(model->world(), recorded);
    Trajectory traj;
    const SolveResult r =
        planner.Plan(cost, it->start, it->goal, task.T, task.duration, instance, &traj);
    INFO(file << " damped: " << r.message);
    CHECK(r.ok());
    CHECK(r.restarts >= 1);  // the first (undamped) attempt still fails
    CHECK(CheckPathWithMujoco(*model, traj.waypoints, 50).colliding_points == 0);
    // A damped solve is a KKT point of the same problem: here, no worse than the SSD plan's
    // style-plus-SSD cost, from which it could have descended.
    Trajectory ssd;
    REQUIRE(planner
                .Plan(PlanningCost(nullptr, 1.0), it->start, it->goal, task.T, task.duration,
                      instance, &ssd)
                .ok());
    CHECK(r.cost <= cost.Eval(ssd.waypoints, nullptr) + 1e-9);
    // The continuation alone (no restarts): SSD's optimum, then the style term ramped up. Its
    // result is the full cost's: the returned path's cost is the full cost at that path.
    PlannerOptions cont = recorded;
    cont.restarts = 0;
    Planner ramp(model->world(), cont);
    Trajectory tc;
    const SolveResult rc =
        ramp.Plan(cost, it->start, it->goal, task.T, task.duration, instance, &tc);
    INFO(file << " continuation: " << rc.message);
    if (rc.ok()) {
      CHECK_THAT(rc.message, Catch::Contains("continuation from SSD's optimum"));
      CHECK(rc.cost == Approx(cost.Eval(tc.waypoints, nullptr)).epsilon(1e-12));
      CHECK(CheckPathWithMujoco(*model, tc.waypoints, 50).colliding_points == 0);
    }
  }
}

TEST_CASE("A long solve plans what every restart and the continuation gave up on") {
  // tests/data/learned_costs/README.md: a neural sad cost whose style term is ~16x SSD.
  const std::string file =
      std::string(STYLECOST_TEST_DATA) + "/learned_costs/sad_neural_bench13.cost.json";
  const Task task = LoadTask(ResolveTaskPath("place"));
  const auto model = LoadScene(task.scene_path);
  const auto robot = std::make_shared<RobotModel>(model->world().robot);
  const StyleCost style = LoadStyleCost(file, robot);
  const WeightedSumCost cost = PlanningCost(&style, 1.0);
  const auto instances = GenerateInstances(task, model->world(), 30, 1);
  REQUIRE(instances.size() == 30);
  const Instance& it = instances[14];
  // As recorded: Ipopt's own filter bound and no stall stop (the next case: the defaults).
  PlannerOptions recorded;
  recorded.max_violation_factor = 1e4;
  recorded.stall_iterations = 0;
  PlannerOptions without = recorded;
  without.long_solve = false;
  Planner short_planner(model->world(), without);
  const SolveResult r0 =
      short_planner.Plan(cost, it.start, it.goal, task.T, task.duration, it.name, nullptr);
  INFO("without the long solve: " << r0.message);
#if STYLECOST_CONDENSED_KKT
  // What tests/data/learned_costs/README.md records is the condensed KKT solver's. MUMPS's
  // iterates differ (a STYLECOST_FORCE_MUMPS build plans this instance at its first attempt),
  // so there only the plan itself is checked.
  const bool condensed = PlannerOptions{}.linear_solver == "condensed";
#else
  const bool condensed = false;
#endif
  if (condensed) CHECK(r0.status == SolveStatus::kIterationLimit);
  Planner planner(model->world(), recorded);
  Trajectory traj;
  const SolveResult r =
      planner.Plan(cost, it.start, it.goal, task.T, task.duration, it.name, &traj);
  INFO("with it: " << r.message);
  CHECK(r.ok());
  if (condensed) CHECK_THAT(r.message, Catch::Contains("a solve of up to 300 iterations"));
  CHECK(r.cost == Approx(cost.Eval(traj.waypoints, nullptr)).epsilon(1e-12));
  CHECK(CheckPathWithMujoco(*model, traj.waypoints, 50).colliding_points == 0);
}

TEST_CASE(
    "The filter bound and the stall stop plan the recorded hard cases in far fewer iterations") {
  // Two of the cases above (tests/data/learned_costs/README.md) with the default options: the
  // handover's first step no longer goes 9 cm into an obstacle (max_violation_factor: 285
  // iterations and 3 restarts before, 106 and 1 now), and place's instance plans at the first
  // attempt (844 iterations, every fallback, before; 93 now). Each plan is as good as the
  // recorded options' (their cost within 1e-3).
  const std::string dir = std::string(STYLECOST_TEST_DATA) + "/learned_costs/";
  struct Case {
    std::string file, task;
    int generated;         // >= 0: GenerateInstances(task, 30, 1)[generated]
    std::string instance;  // else: this shipped instance
  };
  for (const Case& c :
       {Case{"sad_neural_bench13.cost.json", "place", 14, ""},
        Case{"sad_neural_seed3.cost.json", "handover", -1, "held_out_table_to_person"}}) {
    const Task task = LoadTask(ResolveTaskPath(c.task));
    const auto model = LoadScene(task.scene_path);
    const auto robot = std::make_shared<RobotModel>(model->world().robot);
    const StyleCost style = LoadStyleCost(dir + c.file, robot);
    const WeightedSumCost cost = PlanningCost(&style, 1.0);
    const auto instances = c.generated >= 0 ? GenerateInstances(task, model->world(), 30, 1)
                                            : ResolveInstances(task, model->world());
    const auto it = c.generated >= 0
                        ? instances.begin() + c.generated
                        : std::find_if(instances.begin(), instances.end(),
                                       [&](const Instance& i) { return i.name == c.instance; });
    REQUIRE(it != instances.end());
    PlannerOptions recorded;
    recorded.max_violation_factor = 1e4;
    recorded.stall_iterations = 0;
    Planner before(model->world(), recorded), now(model->world(), PlannerOptions{});
    Trajectory t0, t1;
    const SolveResult r0 =
        before.Plan(cost, it->start, it->goal, task.T, task.duration, it->name, &t0);
    const SolveResult r1 =
        now.Plan(cost, it->start, it->goal, task.T, task.duration, it->name, &t1);
    INFO(c.file << " " << c.task << "/" << it->name << ": recorded options " << r0.message << " ("
                << r0.iterations << " iterations); defaults " << r1.message << " (" << r1.iterations
                << ")");
    REQUIRE(r0.ok());
    REQUIRE(r1.ok());
#if STYLECOST_CONDENSED_KKT
    // The recorded iterations are the condensed KKT solver's (MUMPS's iterates differ).
    if (PlannerOptions{}.linear_solver == "condensed") {
      CHECK(r1.restarts < r0.restarts);
      CHECK(2 * r1.iterations < r0.iterations);
    }
#endif
    CHECK(r1.cost <= r0.cost + 1e-3 * std::abs(r0.cost));
    CHECK(CheckPathWithMujoco(*model, t1.waypoints, 50).colliding_points == 0);
  }
}

TEST_CASE(
    "A neural cost file from before the motion inputs loads as the paper's and plans the same") {
  // tests/data/learned_costs/README.md: the plan 986b6c2 made with this file.
  const std::string dir = std::string(STYLECOST_TEST_DATA) + "/learned_costs/";
  const nlohmann::json ref = nlohmann::json::parse(
      std::ifstream(dir + "sad_neural_seed2.carry_held_out_left_to_right.plan.json"));
  const Task task = LoadTask(ResolveTaskPath("carry"));
  const auto model = LoadScene(task.scene_path);
  const auto robot = std::make_shared<RobotModel>(model->world().robot);
  const StyleCost style = LoadStyleCost(dir + "sad_neural_seed2.cost.json", robot);
  const auto* neural = dynamic_cast<const NeuralCost*>(style.cost().get());
  REQUIRE(neural != nullptr);
  CHECK_FALSE(neural->motion());
  CHECK(neural->mlp().inputs() == NeuralInputSize(7, 2, false));
  const auto instances = ResolveInstances(task, model->world());
  const auto it = std::find_if(instances.begin(), instances.end(), [](const Instance& i) {
    return i.name == "held_out_left_to_right";
  });
  REQUIRE(it != instances.end());
  Planner planner(model->world(), PlannerOptions{});
  Trajectory traj;
  const SolveResult r = planner.Plan(PlanningCost(&style, 1.0), it->start, it->goal, task.T,
                                     task.duration, it->name, &traj);
  REQUIRE(r.ok());
  Eigen::MatrixXd old(traj.waypoints.rows(), traj.waypoints.cols());
  const auto& w = ref["waypoints_rad"];
  REQUIRE(w.size() == static_cast<size_t>(old.cols()));
  for (int t = 0; t < old.cols(); ++t)
    for (int j = 0; j < old.rows(); ++j) old(j, t) = w[t][j].get<double>();
#if STYLECOST_CONDENSED_KKT
  CHECK((traj.waypoints - old).cwiseAbs().maxCoeff() == 0.0);
  CHECK(r.cost == ref["cost_value"].get<double>());
#else
  CHECK((traj.waypoints - old).cwiseAbs().maxCoeff() < 0.02);  // MUMPS's iterates differ
#endif
}

namespace {
// A cost with the wrapped cost's value and gradient but only its banded AddHessian (for a
// trajectory cost: a metric), to measure what the dense Hessian buys.
class BandedOnly final : public Cost {
 public:
  explicit BandedOnly(std::shared_ptr<const Cost> c) : c_(std::move(c)) {}
  bool HessianIsExact() const override { return false; }
  int ExpectedDof() const override { return c_->ExpectedDof(); }
  std::string Describe() const override { return c_->Describe() + " (banded)"; }

 private:
  double DoEval(const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::MatrixXd* g) const override {
    return c_->Eval(x, g);
  }
  void DoAddHessian(const Eigen::Ref<const Eigen::MatrixXd>& x, double w,
                    BlockTridiagonal* H) const override {
    c_->AddHessian(x, w, H);
  }
  std::shared_ptr<const Cost> c_;
};
}  // namespace

// Plans a learned cost file on carry's shipped instances with its dense Hessian (each must plan
// collision-free) and with only its banded one; returns the iterations of both.
std::pair<int, int> DenseAndBanded(const std::string& file) {
  const Task task = LoadTask(ResolveTaskPath("carry"));
  const auto model = LoadScene(task.scene_path);
  const auto robot = std::make_shared<RobotModel>(model->world().robot);
  const StyleCost style =
      LoadStyleCost(std::string(STYLECOST_TEST_DATA) + "/learned_costs/" + file, robot);
  REQUIRE(style.cost()->HasDenseHessian());
  const WeightedSumCost dense = PlanningCost(&style, 1.0);
  WeightedSumCost banded;
  banded.AddCost("style", std::make_shared<BandedOnly>(style.cost()), 1.0);
  banded.AddCost("ssd", std::make_shared<SsdCost>(), 1.0, /*base=*/true);
  Planner planner(model->world(), PlannerOptions{});
  int it_dense = 0, it_banded = 0;
  for (const Instance& in : ResolveInstances(task, model->world())) {
    Trajectory traj;
    const SolveResult r =
        planner.Plan(dense, in.start, in.goal, task.T, task.duration, in.name, &traj);
    INFO(file << " " << in.name << " dense: " << r.message);
    CHECK(r.ok());
    CHECK(CheckPathWithMujoco(*model, traj.waypoints, 50).colliding_points == 0);
    it_dense += r.iterations;
    it_banded +=
        planner.Plan(banded, in.start, in.goal, task.T, task.duration, in.name, nullptr).iterations;
  }
  return {it_dense, it_banded};
}

TEST_CASE("A trajectory-level cost plans with its dense Hessian in under half the iterations") {
  const auto [dense, banded] = DenseAndBanded("trajectory_hesitant_bench11.cost.json");
  INFO("iterations: dense " << dense << ", banded metric " << banded);
  CHECK(2 * dense < banded);  // measured: 177 against 1,497 on the 5 instances
}

TEST_CASE("A neural cost with motion inputs plans with its dense Hessian in fewer iterations") {
  const auto [dense, banded] = DenseAndBanded("neural_motion_sad_bench11.cost.json");
  INFO("iterations: dense " << dense << ", frozen-context Gauss-Newton " << banded);
  CHECK(2 * dense < banded);  // measured: 198 against 3,654 on the 5 instances
}
