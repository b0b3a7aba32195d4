// Tracked execution in MuJoCo: tracking bounds, contacts, the tracked states and their file.
#include "sim/executor.h"

#include <mujoco/mujoco.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <set>

#include "core/error.h"
#include "core/planning/optimizer.h"
#include "tasks/robot_file.h"
#include "tests/test_util.h"

using namespace stylecost;
namespace fs = std::filesystem;

namespace {

WeightedSumCost Ssd() {
  WeightedSumCost c;
  c.AddCost("ssd", std::make_shared<SsdCost>(), 1.0);
  return c;
}

// Stated tracking bounds (README "Executing trajectories").
constexpr double kMaxJointError = 2e-3;  // rad
constexpr double kRmsJointError = 3e-4;  // rad
constexpr double kMaxEeError = 2e-3;     // m

Trajectory PlanFirst(const std::string& task_name, std::shared_ptr<const MujocoModel>* model) {
  const Task task = LoadTask(ResolveTaskPath(task_name));
  *model = LoadScene(task.scene_path);
  const auto inst = ResolveInstances(task, (*model)->world());
  Planner planner((*model)->world(), PlannerOptions{});
  Trajectory traj;
  const SolveResult r =
      planner.Plan(Ssd(), inst[0].start, inst[0].goal, task.T, task.duration, "t", &traj);
  REQUIRE(r.ok());
  return traj;
}

}  // namespace

TEST_CASE("Every planned task trajectory tracks within the stated bounds, without contact") {
  for (const char* name : {"carry", "place", "handover"}) {
    const Task task = LoadTask(ResolveTaskPath(name));
    const auto model = LoadScene(task.scene_path);
    const auto instances = ResolveInstances(task, model->world());
    Planner planner(model->world(), PlannerOptions{});
    for (const Instance& inst : instances) {
      Trajectory traj;
      const SolveResult r =
          planner.Plan(Ssd(), inst.start, inst.goal, task.T, task.duration, inst.name, &traj);
      REQUIRE(r.ok());
      const TrackedMotion m = Execute(*model, traj);
      const TrackingReport& rep = m.report;
      INFO(name << "/" << inst.name << ": " << rep.Summary());
      CHECK(rep.ok());
      CHECK_FALSE(rep.collided());
      CHECK_FALSE(rep.saturated());
      CHECK(rep.warnings.empty());
      CHECK(rep.max_joint_error < kMaxJointError);
      CHECK(rep.rms_joint_error < kRmsJointError);
      CHECK(rep.max_ee_error < kMaxEeError);
      CHECK(rep.final_joint_error < kMaxJointError);
      CHECK(m.num_steps() == static_cast<int>(std::lround(traj.duration / rep.dt)) + 1);
      CHECK(m.time[m.num_steps() - 1] == Approx(traj.duration).margin(1e-9));
      // The reference is the planner's path: it passes through the waypoints.
      for (int t = 0; t < traj.num_waypoints(); ++t)
        CHECK((m.waypoint_q.col(t) - traj.waypoints.col(t)).cwiseAbs().maxCoeff() < kMaxJointError);
      // Torques stay within the motors' limits (30.5 and 6.8 N m).
      CHECK(m.tau.topRows(4).cwiseAbs().maxCoeff() <= 30.5 + 1e-9);
      CHECK(m.tau.bottomRows(3).cwiseAbs().maxCoeff() <= 6.8 + 1e-9);
    }
  }
}

TEST_CASE("Tracking without the inertia feedforward is worse but stable") {
  std::shared_ptr<const MujocoModel> model;
  const Trajectory traj = PlanFirst("carry", &model);
  TrackingOptions o;
  const TrackedMotion with = Execute(*model, traj, o);
  o.feedforward = false;
  const TrackedMotion without = Execute(*model, traj, o);
  CHECK(without.report.warnings.empty());
  CHECK(without.report.max_joint_error > 3 * with.report.max_joint_error);
  CHECK(without.report.max_joint_error < 0.05);
  // Holding the goal afterwards settles onto it.
  o.feedforward = true;
  o.hold_s = 0.5;
  const TrackedMotion held = Execute(*model, traj, o);
  CHECK(held.num_steps() == with.num_steps() + 250);
  CHECK(held.report.final_joint_error < 1e-6);
  CHECK(held.report.final_joint_error < 1e-3 * with.report.final_joint_error);
}

TEST_CASE("A trajectory through the table is reported as colliding") {
  const auto model = LoadScene(test::ScenePath("handover"));  // home is clear there
  const RobotModel& robot = model->world().robot;
  Eigen::VectorXd goal = robot.home;
  goal[1] = 2.0;  // shoulder pitched forward: the upper arm points down into the table top
  goal[3] = 0.3;
  Trajectory traj{StraightLine(robot.home, goal, 10), 2.0};
  const TrackedMotion m = Execute(*model, traj);
  INFO(m.report.Summary());
  REQUIRE(m.report.collided());
  CHECK_FALSE(m.report.ok());
  bool table = false;
  for (const ContactEvent& c : m.report.contacts) {
    table |= c.geom1 == "table" || c.geom2 == "table";
    CHECK(c.min_distance < 0);
    CHECK(c.first_time <= c.last_time);
    CHECK(c.steps > 0);
  }
  CHECK(table);
  CHECK_THAT(m.report.Summary(), Catch::Contains("COLLIDED") && Catch::Contains("table"));
  // The table stops the arm: it does not reach the goal.
  CHECK(m.report.max_joint_error > 0.05);
}

TEST_CASE("Tracked end-effector states: waypoint samples, velocities and pointing direction") {
  std::shared_ptr<const MujocoModel> model;
  const Trajectory traj = PlanFirst("handover", &model);
  const TrackedMotion m = Execute(*model, traj);
  REQUIRE(m.waypoint_ee.size() == static_cast<size_t>(traj.num_waypoints()));
  const double dt = m.report.dt;
  for (int i = 0; i < traj.num_waypoints(); ++i) {
    CHECK(m.waypoint_time[i] == Approx(traj.time(i)));
    // The sample is MuJoCo's end-effector pose of the tracked joints at that time (linear
    // interpolation between two 2 ms steps: well under 0.1 mm).
    const Eigen::Isometry3d X = MujocoEePose(*model, m.waypoint_q.col(i));
    CHECK((X.translation() - m.waypoint_ee[i].position).norm() < 1e-4);
    CHECK((X.linear().col(2) - m.waypoint_ee[i].direction).norm() < 1e-3);
  }
  // Velocity is the derivative of position, world frame. MuJoCo's Euler step moves the
  // joints by dt * qd[k+1], so compare the forward difference with the next velocity.
  double worst = 0, worst_w = 0, peak = 0;
  for (int k = 0; k + 1 < m.num_steps(); ++k) {
    const Eigen::Vector3d fd = (m.ee[k + 1].position - m.ee[k].position) / dt;
    worst = std::max(worst, (fd - m.ee[k + 1].velocity).norm());
    peak = std::max(peak, m.ee[k].velocity.norm());
    const Eigen::Quaterniond dq = m.ee[k + 1].orientation * m.ee[k].orientation.inverse();
    const Eigen::AngleAxisd aa(dq);
    const Eigen::Vector3d w_fd = aa.axis() * aa.angle() / dt;
    worst_w = std::max(worst_w, (w_fd - m.ee[k + 1].angular_velocity).norm());
  }
  INFO("peak end-effector speed " << peak << " m/s");
  CHECK(peak > 0.1);
  CHECK(worst < 1e-3);    // m/s
  CHECK(worst_w < 3e-3);  // rad/s
  // The hand starts at rest and arrives nearly at rest (tracking lag).
  CHECK(m.ee.front().velocity.norm() < 1e-9);
  CHECK(m.ee.back().velocity.norm() < 0.01 * peak);
}

TEST_CASE("Tracked motion files round-trip and bad ones name the field") {
  std::shared_ptr<const MujocoModel> model;
  const Trajectory traj = PlanFirst("carry", &model);
  const TrackedMotion m = Execute(*model, traj);
  const fs::path dir = fs::temp_directory_path() / "stylecost_tracked_test";
  fs::create_directories(dir);
  const std::string path = (dir / "m.json").string();
  WriteTrackedFile(path, m, {{"note", "test"}});
  const TrackedMotion r = ReadTrackedFile(path);
  CHECK(r.joint_names == m.joint_names);
  CHECK(r.num_steps() == m.num_steps());
  CHECK((r.q - m.q).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((r.waypoint_q - m.waypoint_q).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((r.waypoint_ee[3].position - m.waypoint_ee[3].position).norm() < 1e-12);
  CHECK(r.waypoint_ee[3].orientation.angularDistance(m.waypoint_ee[3].orientation) < 1e-9);
  CHECK(r.report.max_joint_error == m.report.max_joint_error);
  CHECK_FALSE(fs::exists(path + ".tmp"));

  auto write = [&](const std::string& name, const std::string& text) {
    return test::WriteText(dir, name, text);
  };
  CHECK_THROWS_WITH(ReadTrackedFile(write("fmt.json", R"({"format": "x", "version": 1})")),
                    Catch::Contains("fmt.json: format: expected \"stylecost.tracked\""));
  nlohmann::json j = ToJson(m);
  j["steps"]["q_rad"][5] = {1, 2};
  CHECK_THROWS_WITH(ReadTrackedFile(write("short.json", j.dump())),
                    Catch::Contains("steps.q_rad[5]: expected 7 numbers"));
  j = ToJson(m);
  j["waypoints"].erase("ee");
  CHECK_THROWS_WITH(ReadTrackedFile(write("noee.json", j.dump())),
                    Catch::Contains("missing field 'waypoints.ee'"));
}

TEST_CASE("Execute rejects a trajectory that does not fit the model") {
  const auto model = LoadScene(test::ScenePath("carry"));
  Trajectory six{Eigen::MatrixXd::Zero(6, 10), 3.0};
  CHECK_THROWS_WITH(Execute(*model, six), Catch::Contains("has 6 joints but model"));
  Trajectory bad{Eigen::MatrixXd::Zero(7, 10), -1.0};
  CHECK_THROWS_AS(Execute(*model, bad), InputError);
  Trajectory nan{Eigen::MatrixXd::Zero(7, 10), 3.0};
  nan.waypoints(2, 4) = NAN;
  CHECK_THROWS_AS(Execute(*model, nan), InputError);
}

TEST_CASE("The contact filter finds exactly MuJoCo's own contacts") {
  std::mt19937_64 rng(7);
  int compared = 0, with_contacts = 0;
  for (const char* scene : {"carry", "place", "handover"}) {
    const auto model = LoadScene(test::ScenePath(scene));  // installs the filter
    const mjModel* m = model->model();
    mjData* d = mj_makeData(m);
    for (int n = 0; n < 300; ++n) {
      const Eigen::VectorXd q = test::RandomConfiguration(model->world().robot, &rng);
      std::set<std::tuple<int, int, long>> a, b;
      for (int pass = 0; pass < 2; ++pass) {
        const auto saved = mjcb_contactfilter;
        if (pass == 1) mjcb_contactfilter = nullptr;  // MuJoCo's default filter
        for (int j = 0; j < m->nq; ++j) d->qpos[j] = q[j];
        mj_fwdPosition(m, d);
        mjcb_contactfilter = saved;
        for (int c = 0; c < d->ncon; ++c)
          (pass ? b : a)
              .insert({d->contact[c].geom1, d->contact[c].geom2,
                       std::lround(d->contact[c].dist * 1e9)});
      }
      CHECK(a == b);
      with_contacts += !a.empty();
      ++compared;
    }
    mj_deleteData(d);
  }
  CHECK(compared == 900);
  CHECK(with_contacts > 50);  // the comparison covered colliding configurations
}
