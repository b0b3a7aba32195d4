// Robots as data (issue 26): every shipped robot in every shipped scene, a URDF arm, and the
// errors a robot file can give.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <random>

#include "core/collision/collision.h"
#include "core/collision/safe_pairs.h"
#include "core/error.h"
#include "core/planning/optimizer.h"
#include "learn/runner/experiment_config.h"
#include "learn/runner/scenes.h"
#include "tasks/robot_file.h"
#include "tasks/task.h"
#include "tests/test_util.h"

using namespace stylecost;
namespace fs = std::filesystem;

namespace {

void Write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

// A scene that takes a robot: the table and a post to plan around.
const char* kPostScene = R"(<mujoco model="post">
  <worldbody>
    <geom name="floor" type="plane" size="2 2 0.1" contype="0" conaffinity="0"/>
    <geom name="post" type="box" pos="0.35 0 0.25" size="0.04 0.04 0.25"/>
    <body name="robot_mount" pos="0 0 0"/>
  </worldbody>
</mujoco>
)";

// A 4-joint URDF arm with sphere collisions (URDF has no capsule); limits, effort, masses.
const char* kUrdf = R"(<?xml version="1.0"?>
<robot name="urdfarm">
  <link name="base_link"/>
  <link name="l1"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.1"/><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="l2"><inertial><origin xyz="0 0 0.15"/><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.15"/><geometry><sphere radius="0.04"/></geometry></collision></link>
  <link name="l3"><inertial><origin xyz="0 0 0.15"/><mass value="0.8"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.15"/><geometry><sphere radius="0.035"/></geometry></collision></link>
  <link name="l4"><inertial><origin xyz="0 0 0.05"/><mass value="0.3"/><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.05"/><geometry><sphere radius="0.03"/></geometry></collision></link>
  <joint name="a1" type="revolute"><parent link="base_link"/><child link="l1"/><origin xyz="0 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="40" velocity="2"/></joint>
  <joint name="a2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0 0.2"/>
    <axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="40" velocity="2"/></joint>
  <joint name="a3" type="revolute"><parent link="l2"/><child link="l3"/><origin xyz="0 0 0.3"/>
    <axis xyz="0 1 0"/><limit lower="-2.5" upper="2.5" effort="20" velocity="2"/></joint>
  <joint name="a4" type="revolute"><parent link="l3"/><child link="l4"/><origin xyz="0 0 0.3"/>
    <axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="10" velocity="2"/></joint>
</robot>
)";

}  // namespace

TEST_CASE("Every shipped robot's forward kinematics equals MuJoCo's site pose") {
  const std::vector<std::string> robots = ShippedRobots();
  REQUIRE(robots.size() >= 3);
  for (const std::string& name : robots) {
    INFO(name);
    const auto model = LoadScene(test::ScenePath("place"), name);
    const RobotModel& r = model->world().robot;
    CHECK(r.name == name);
    KinematicsData kin;
    std::mt19937_64 rng(3);
    for (int i = 0; i < 50; ++i) {
      const Eigen::VectorXd q = test::RandomConfiguration(r, &rng);
      kin.Compute(r, q);
      const Eigen::Isometry3d a = kin.EePose(r), b = MujocoEePose(*model, q);
      CHECK((a.translation() - b.translation()).norm() < 1e-9);
      CHECK((a.linear() - b.linear()).norm() < 1e-9);
    }
  }
}

TEST_CASE("FCL and MuJoCo agree on collisions of every shipped robot") {
  for (const std::string& name : ShippedRobots()) {
    INFO(name);
    const auto model = LoadScene(test::ScenePath("place"), name);
    CollisionChecker checker(model->world());
    std::mt19937_64 rng(9);
    int agree = 0, n = 0, colliding = 0;
    for (int i = 0; i < 600; ++i) {
      const Eigen::VectorXd q = test::RandomConfiguration(model->world().robot, &rng);
      checker.SetConfiguration(q);
      const double d = checker.MinDistance(nullptr);
      if (std::abs(d) < 2e-3) continue;  // too close to call for either
      // MuJoCo 2.2.2's capsule-box test finds no contact when a capsule's axis passes through a
      // thin box (the 5 cm table top); FCL does. Compare shallow contacts only.
      if (d < -0.02) continue;
      const bool fcl_hit = d < 0;
      const bool mj_hit = !MujocoContacts(*model, q).empty();
      agree += fcl_hit == mj_hit;
      colliding += mj_hit;
      ++n;
    }
    CHECK(colliding > 5);
    CHECK(agree == n);
  }
}

TEST_CASE("Self pairs proved safe never come within the clearance on any shipped robot") {
  // core/collision/safe_pairs.h: a proof over the joint limits. Checked against random
  // configurations, and against itself: asked for a clearance above a proved pair's smallest
  // sampled distance, it must not prove that pair.
  for (const std::string& name : ShippedRobots())
    for (const char* scene : {"carry", "place"}) {
      INFO(name << " " << scene);
      const auto model = LoadScene(test::ScenePath(scene), name);
      const CollisionWorld& w = model->world();
      SafePairOptions o;
      o.clearance = 0.021;
      const std::vector<char> safe = PairsNeverWithin(w, o);
      REQUIRE(safe.size() == w.pairs.size());
      CollisionChecker checker(w);
      std::mt19937_64 rng(31);
      std::vector<double> smallest(w.pairs.size(), 1e9);
      for (int i = 0; i < 20000; ++i) {
        checker.SetConfiguration(test::RandomConfiguration(w.robot, &rng));
        for (size_t p = 0; p < w.pairs.size(); ++p)
          if (safe[p])
            smallest[p] = std::min(smallest[p], checker.Distance(static_cast<int>(p)).distance);
      }
      int proved = 0;
      for (size_t p = 0; p < w.pairs.size(); ++p) {
        if (!safe[p]) continue;
        ++proved;
        INFO(w.PairName(static_cast<int>(p)) << ": smallest sampled distance " << smallest[p]);
        CHECK(w.IsArmShape(w.pairs[p][1]));
        CHECK(smallest[p] > o.clearance);
      }
      CHECK(proved >= 1);
      // Tight: at a clearance just above the closest proved pair's sampled minimum, that pair
      // is not proved.
      const auto closest = std::min_element(smallest.begin(), smallest.end()) - smallest.begin();
      SafePairOptions above = o;
      above.clearance = smallest[closest] + 1e-3;
      CHECK_FALSE(PairsNeverWithin(w, above)[closest]);
    }
}

TEST_CASE("With the pair proof proved self pairs get no rows and plans stay collision-free") {
  const Task task = LoadTask(ResolveTaskPath("carry"));
  const auto model = LoadScene(task.scene_path);
  const std::vector<Instance> inst = ResolveInstances(task, model->world());
  PlannerOptions on;
  on.prove_safe_pairs = true;
  Planner with(model->world(), on), without(model->world(), PlannerOptions{});
  int fewer = 0;
  for (const Instance& it : inst) {
    INFO(it.name);
    Trajectory t;
    const SolveResult a =
        with.Plan(test::Ssd(), it.start, it.goal, task.T, task.duration, it.name, &t);
    const SolveResult b =
        without.Plan(test::Ssd(), it.start, it.goal, task.T, task.duration, it.name, nullptr);
    REQUIRE(a.ok());
    CHECK(a.pairs_used <= b.pairs_used);
    fewer += a.pairs_used < b.pairs_used;
    CHECK(CheckPathWithMujoco(*model, t.waypoints, 50).colliding_points == 0);
  }
  CHECK(fewer > 0);
}

TEST_CASE("Every shipped task plans collision-free on every shipped robot") {
  for (const std::string& robot : ShippedRobots())
    for (const char* t : {"carry", "place", "handover"}) {
      INFO(robot << " " << t);
      const Task task = LoadTask(ResolveTaskPath(t));
      const auto model = LoadScene(task.scene_path, robot);
      const std::vector<Instance> inst = ResolveInstances(task, model->world());
      REQUIRE(inst.size() == task.instances.size());
      Planner planner(model->world(), PlannerOptions{});
      const WeightedSumCost ssd = test::Ssd();
      for (size_t i = 0; i < inst.size() && i < 2; ++i) {
        Trajectory traj;
        const SolveResult r =
            planner.Plan(ssd, inst[i].start, inst[i].goal, task.T, task.duration, "", &traj);
        INFO(inst[i].name << ": " << r.message);
        CHECK(r.ok());
        CHECK(CheckPathWithMujoco(*model, traj.waypoints, 20).colliding_points == 0);
      }
    }
}

TEST_CASE("A URDF arm composed into a scene loads and plans around an obstacle") {
  const fs::path dir = fs::temp_directory_path() / "stylecost_urdf_robot";
  fs::remove_all(dir);
  Write(dir / "arm.urdf", kUrdf);
  Write(dir / "arm.yaml", R"(model: arm.urdf
end_effector: {body: l4, pos: [0, 0, 0.1]}
home: [0, 0.5, 0.8, 0.5]
torque_limits: [40, 40, 20, 10]
)");
  Write(dir / "post.xml", kPostScene);
  const auto model = LoadScene((dir / "post.xml").string(), (dir / "arm.yaml").string());
  const CollisionWorld& w = model->world();
  CHECK(w.robot.dof() == 4);
  CHECK(w.robot.name == "arm");
  CHECK(w.robot.joint_names == std::vector<std::string>{"a1", "a2", "a3", "a4"});
  CHECK(w.robot.upper[2] == Approx(2.5));
  CHECK(w.robot.shapes.size() == 4);
  CHECK(model->JointsWithoutMotor().empty());  // torque_limits gave each joint a motor
  // From one side of the post to the other: the straight line hits it.
  const Eigen::Vector4d a(0.8, 0.9, 0.6, 0.3), b(-0.8, 0.9, 0.6, 0.3);
  Eigen::MatrixXd line(4, 10);
  for (int t = 0; t < 10; ++t) line.col(t) = a + (b - a) * t / 9.0;
  CHECK(CheckPathWithMujoco(*model, line, 10).colliding_points > 0);
  Planner planner(w, PlannerOptions{});
  Trajectory traj;
  const SolveResult r = planner.Plan(test::Ssd(), a, b, 10, 3.0, "urdf", &traj);
  INFO(r.message);
  CHECK(r.ok());
  CHECK(CheckPathWithMujoco(*model, traj.waypoints, 20).colliding_points == 0);
  // FCL's distances agree with MuJoCo's contacts on random configurations.
  CollisionChecker checker(w);
  std::mt19937_64 rng(4);
  int agree = 0, n = 0;
  for (int i = 0; i < 200; ++i) {
    const Eigen::VectorXd q = test::RandomConfiguration(w.robot, &rng);
    checker.SetConfiguration(q);
    const double d = checker.MinDistance(nullptr);
    if (std::abs(d) < 2e-3) continue;
    agree += (d < 0) == !MujocoContacts(*model, q).empty();
    ++n;
  }
  CHECK(agree == n);
  fs::remove_all(dir);
}

TEST_CASE("Bad robot files name the file and the element") {
  const fs::path dir = fs::temp_directory_path() / "stylecost_bad_robots";
  fs::remove_all(dir);
  Write(dir / "post.xml", kPostScene);
  const std::string scene = (dir / "post.xml").string();
  const std::string arm = R"(<mujoco>
  <compiler angle="radian"/>
  <worldbody>
    <body name="b1" pos="0 0 0.1">
      JOINT
      <geom name="g1" type="capsule" fromto="0 0 0 0 0 0.3" size="0.04"/>
      <body name="b2" pos="0 0 0.3">
        <joint name="j2" axis="0 1 0" range="-2 2" limited="true"/>
        <geom name="g2" type="capsule" fromto="0 0 0 0 0 0.3" size="0.03"/>
        SITE
      </body>
    </body>
  </worldbody>
</mujoco>
)";
  auto model_with = [&](const std::string& joint, const std::string& site) {
    std::string s = arm;
    s.replace(s.find("JOINT"), 5, joint);
    s.replace(s.find("SITE"), 4, site);
    return s;
  };
  const std::string hinge = R"(<joint name="j1" axis="0 0 1" range="-3 3" limited="true"/>)";
  auto expect = [&](const std::string& yaml, const std::string& xml, const std::string& what) {
    Write(dir / "r.yaml", yaml);
    Write(dir / "r.xml", xml);
    INFO(yaml << xml);
    CHECK_THROWS_WITH(LoadScene(scene, (dir / "r.yaml").string()), Catch::Contains(what));
  };
  const std::string ok_site = R"(<site name="tip" pos="0 0 0.3"/>)";
  // No end effector named, and no site "ee".
  expect("model: r.xml\n", model_with(hinge, ok_site), "r.yaml: end_effector: not given");
  // A site that is not there.
  expect("model: r.xml\nend_effector: {site: tool}\n", model_with(hinge, ok_site),
         "r.yaml: end_effector.site: the model " + (dir / "r.xml").string() +
             " has no site named 'tool'");
  expect("model: r.xml\nend_effector: {body: hand}\n", model_with(hinge, ok_site),
         "has no body named 'hand'");
  // A free joint and a slide joint: the model's file and line.
  expect("model: r.xml\nend_effector: {site: tip}\n",
         model_with("<freejoint name=\"free\"/>", ok_site),
         "r.xml:5: joint free: only hinge joints are supported");
  expect("model: r.xml\nend_effector: {site: tip}\n",
         model_with(R"(<joint name="s1" type="slide" axis="0 0 1" range="0 1" limited="true"/>)",
                    ok_site),
         "r.xml:5: joint s1: only hinge joints are supported");
  // A mesh file that is not there.
  std::string mesh = model_with(hinge, ok_site);
  mesh.replace(mesh.find("<worldbody>"), 11,
               "<asset><mesh name=\"m\" file=\"meshes/link.stl\"/></asset><worldbody>");
  expect("model: r.xml\nend_effector: {site: tip}\n", mesh, "MuJoCo could not load the robot");
  // A flat mesh has no convex hull: MuJoCo's message names the mesh.
  std::string flat = model_with(hinge, ok_site);
  flat.replace(flat.find("<worldbody>"), 11,
               "<asset><mesh name=\"flat\" vertex=\"0 0 0  0.1 0 0  0 0.1 0  0.1 0.1 0\"/></asset>"
               "<worldbody>");
  flat.replace(flat.find("<geom name=\"g2\""), 0,
               "<geom name=\"plate\" type=\"mesh\" mesh=\"flat\" mass=\"0.1\"/>\n");
  expect("model: r.xml\nend_effector: {site: tip}\n", flat, "Object name = flat");
  // The YAML file itself.
  expect("model: r.xml\nend_efector: {site: tip}\n", model_with(hinge, ok_site),
         "r.yaml:2: end_efector: unknown key");
  expect("model: r.stl\n", model_with(hinge, ok_site), "r.yaml:1: model: file not found");
  expect("model: r.xml\nend_effector: {site: tip}\nhome: [0, 0, 0]\n", model_with(hinge, ok_site),
         "r.yaml: home: expected 2 joint angles");
  expect("model: r.xml\nend_effector: {site: tip}\nignore_collisions: [[b1, b9]]\n",
         model_with(hinge, ok_site), "ignore_collisions: the model");
  CHECK_THROWS_WITH(LoadScene(scene, "ur3"), Catch::Contains("robot 'ur3' is not a shipped robot"));
  // A scene with its own arm takes no other robot.
  Write(dir / "own.xml", model_with(hinge, R"(<site name="ee" pos="0 0 0.3"/>)"));
  CHECK_THROWS_WITH(LoadScene((dir / "own.xml").string(), "panda"),
                    Catch::Contains("holds its own arm"));
  CHECK(LoadScene((dir / "own.xml").string())->world().robot.dof() == 2);
  fs::remove_all(dir);
}

TEST_CASE("An experiment's seed never changes its task instances on any robot") {
  // On the Panda and the UR5e every shipped instance's IK falls back to random restarts: when
  // the experiment's seed drew them, seed 2 was another task than seed 1.
  ExperimentConfig c =
      LoadExperiment(std::string(STYLECOST_SOURCE_DIR) + "/experiments/paper.yaml");
  for (const std::string& robot : ShippedRobots()) {
    INFO(robot);
    c.robot = robot;
    c.seed = 1;
    const RunScenes a = LoadScenes(c);
    c.seed = 2;
    const RunScenes b = LoadScenes(c);
    REQUIRE(a.scenes.size() == b.scenes.size());
    for (size_t k = 0; k < a.scenes.size(); ++k)
      for (const auto& [x, y] : {std::pair{&a.scenes[k].train, &b.scenes[k].train},
                                 std::pair{&a.scenes[k].held_out, &b.scenes[k].held_out}}) {
        REQUIRE(x->size() == y->size());
        for (size_t i = 0; i < x->size(); ++i) {
          CHECK((*x)[i].start == (*y)[i].start);
          CHECK((*x)[i].goal == (*y)[i].goal);
        }
      }
  }
}
