#include <algorithm>
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <tuple>

#include "core/neural_cost.h"
#include "core/planning/ipopt_clock.h"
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

TEST_CASE("Ipopt's task timers read stylecost's clock instead of getrusage") {
  // core/planning/ipopt_clock.cc: libipopt's own calls must bind to the program's definitions,
  // or every plan pays ~1,000 getrusage system calls again.
  const Task task = LoadTask(ResolveTaskPath("carry"));
  const auto model = LoadScene(task.scene_path);
  const auto inst = ResolveInstances(task, model->world());
  Planner planner(model->world(), {});
  const uint64_t before = IpoptClockReads();
  const auto r = planner.Plan(Ssd(), inst[0].start, inst[0].goal, 10, 3, "a", nullptr);
  REQUIRE(r.ok());
  INFO(r.iterations << " iterations, " << IpoptClockReads() - before << " clock reads");
  CHECK(IpoptClockReads() - before >= 4 * static_cast<uint64_t>(r.iterations));
  const double t0 = Ipopt::CpuTime();
  CHECK(Ipopt::SysTime() == 0.0);
  CHECK(Ipopt::CpuTime() >= t0);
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
  const Instance& it = instances[16];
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

namespace {

// Plans generated instance `index` of GenerateInstances(task, 30, 1) (index < 0: the shipped
// instance `name`) with a learned cost file, once with `before` and once with `after` (the
// defaults unless given).
struct BeforeAfter {
  SolveResult r0, r1;
  Trajectory t0, t1;
};
BeforeAfter PlanTwice(const std::string& file, const std::string& task_name, int index,
                      const std::string& name, const PlannerOptions& before,
                      const PlannerOptions& after = PlannerOptions{}) {
  const Task task = LoadTask(ResolveTaskPath(task_name));
  const auto model = LoadScene(task.scene_path);
  const auto robot = std::make_shared<RobotModel>(model->world().robot);
  const StyleCost style =
      LoadStyleCost(std::string(STYLECOST_TEST_DATA) + "/learned_costs/" + file, robot);
  const WeightedSumCost cost = PlanningCost(&style, 1.0);
  const auto instances = index >= 0 ? GenerateInstances(task, model->world(), 30, 1)
                                    : ResolveInstances(task, model->world());
  const auto it = index >= 0 ? instances.begin() + index
                             : std::find_if(instances.begin(), instances.end(),
                                            [&](const Instance& i) { return i.name == name; });
  REQUIRE(it != instances.end());
  BeforeAfter out;
  Planner p0(model->world(), before), p1(model->world(), after);
  out.r0 = p0.Plan(cost, it->start, it->goal, task.T, task.duration, it->name, &out.t0);
  out.r1 = p1.Plan(cost, it->start, it->goal, task.T, task.duration, it->name, &out.t1);
  CHECK(CheckPathWithMujoco(*model, out.t1.waypoints, 50).colliding_points == 0);
  return out;
}

// The recorded iterations are the condensed KKT solver's (MUMPS's iterates differ).
bool Condensed() {
#if STYLECOST_CONDENSED_KKT
  return PlannerOptions{}.linear_solver == "condensed";
#else
  return false;
#endif
}

}  // namespace

TEST_CASE("The filter bound keeps a learned cost's first step from going deep into an obstacle") {
  // tests/data/learned_costs/README.md: with Ipopt's own bound (theta_max_fact 1e4) bench13
  // on place's generated instance 16 takes 1,265 iterations (5 restarts); with ours it plans
  // at the first attempt in 82, at the same cost. Both with the stall tolerance this was
  // recorded with (1e-4): the looser default (1e-3) also stops Ipopt's bound's zigzags,
  // which is the stall rule's work, not the bound's.
  PlannerOptions ours;
  ours.stall_tolerance = 1e-4;
  PlannerOptions ipopt_bound = ours;
  ipopt_bound.max_violation_factor = 1e4;
  const BeforeAfter b =
      PlanTwice("sad_neural_bench13.cost.json", "place", 16, "", ipopt_bound, ours);
  INFO("Ipopt's bound: " << b.r0.message << " (" << b.r0.iterations << " iterations); ours: "
                         << b.r1.message << " (" << b.r1.iterations << ")");
  REQUIRE(b.r0.ok());
  REQUIRE(b.r1.ok());
  if (Condensed()) CHECK(2 * b.r1.iterations < b.r0.iterations);
  CHECK(b.r1.cost <= b.r0.cost + 1e-3 * std::abs(b.r0.cost));
}

TEST_CASE("A solve that zigzags at a kink stops as stalled instead of failing at the limit") {
  // bench13's generated place instance 18: the box settles on a kink of its rows and Ipopt
  // zigzags there (the objective within 1e-4) to the iteration limit; every fallback does the
  // same (1,183 iterations, then iteration_limit). With the stall stop the first attempt ends
  // there, planned (78 iterations at stall_tolerance 1e-4, 63 at 1e-3), no worse than where
  // the limit left it.
  PlannerOptions no_stall;
  no_stall.stall_iterations = 0;
  for (const int index : {18}) {
    const BeforeAfter b = PlanTwice("sad_neural_bench13.cost.json", "place", index, "", no_stall);
    INFO("instance " << index << " without the stall stop: " << b.r0.message << " ("
                     << b.r0.iterations << " iterations); with it: " << b.r1.message << " ("
                     << b.r1.iterations << ")");
    REQUIRE(b.r1.ok());
    if (Condensed()) {
      CHECK(b.r0.status == SolveStatus::kIterationLimit);
      CHECK(b.r1.stalled);
      char tol[16];
      std::snprintf(tol, sizeof tol, "%.0e", PlannerOptions{}.stall_tolerance);
      CHECK_THAT(b.r1.message,
                 Catch::Contains(std::string("stalled: the objective stayed within ") + tol));
      CHECK(b.r1.restarts == 0);
      CHECK(4 * b.r1.iterations < b.r0.iterations);
    }
    CHECK(b.r1.cost <= b.r0.cost + 1e-3 * std::abs(b.r0.cost));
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
  Eigen::MatrixXd old(robot->dof(), task.T);
  const auto& w = ref["waypoints_rad"];
  REQUIRE(w.size() == static_cast<size_t>(old.cols()));
  for (int t = 0; t < old.cols(); ++t)
    for (int j = 0; j < old.rows(); ++j) old(j, t) = w[t][j].get<double>();
  // The file means what it meant: its cost of 986b6c2's plan is what 986b6c2 recorded, to the
  // last bit (the cost's arithmetic is unchanged; the planner's has changed since).
  const WeightedSumCost cost = PlanningCost(&style, 1.0);
  CHECK(cost.Eval(old, nullptr) == ref["cost_value"].get<double>());
  // And today's planner finds the same optimum (the same local minimum, to its tolerance).
  Planner planner(model->world(), PlannerOptions{});
  Trajectory traj;
  const SolveResult r =
      planner.Plan(cost, it->start, it->goal, task.T, task.duration, it->name, &traj);
  REQUIRE(r.ok());
  INFO("max waypoint difference " << (traj.waypoints - old).cwiseAbs().maxCoeff() << " rad");
  CHECK((traj.waypoints - old).cwiseAbs().maxCoeff() < 0.02);
  CHECK(r.cost == Approx(ref["cost_value"].get<double>()).epsilon(1e-4));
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
  // The stall tolerance these were recorded with: the default's (1e-3) also stops the banded
  // metric's zigzags early (385 iterations, MUMPS build), which is the stall rule's doing, not
  // the Hessian's.
  PlannerOptions recorded;
  recorded.stall_tolerance = 1e-4;
  Planner planner(model->world(), recorded);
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

TEST_CASE("A refinement to denser samples keeps the soft-min's bound below the samples' minimum") {
  // The Panda's link2/link4 pair stays 2.73 cm apart whatever the path (above the 2 cm
  // margin). The soft-min of a segment's K + 1 samples lies up to tau log(K + 1) below their
  // minimum: 2.18 cm for K = 3, but 1.95 cm for the K = 6 of a refinement at the same tau, a
  // row no path could meet (restoration failed; bench-plan --robot panda: place 78% planned).
  // The refinement lowers tau to keep the bound: generated place instance 48 refines and plans.
  const Task task = LoadTask(ResolveTaskPath("place"));
  const auto model = LoadScene(task.scene_path, "panda");
  const auto instances = GenerateInstances(task, model->world(), 49, 1);
  REQUIRE(instances.size() == 49);
  Planner planner(model->world(), PlannerOptions{});
  Trajectory traj;
  const SolveResult r = planner.Plan(PlanningCost(nullptr, 1.0), instances[48].start,
                                     instances[48].goal, task.T, task.duration, "place_48", &traj);
  INFO(r.message);
  CHECK(r.ok());
  CHECK(r.samples_per_segment == 6);
  CHECK(CheckPathWithMujoco(*model, traj.waypoints, 50).colliding_points == 0);
}
