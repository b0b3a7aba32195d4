// --robot across the program (issue 26): plans, videos, check-model, generated tasks and a
// 6-DOF neural cost on the shipped arms, and the errors a user meets.
#include <array>
#include <catch2/catch.hpp>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/file_util.h"
#include "core/trajectory_io.h"
#include "tests/test_util.h"

using namespace stylecost;
namespace fs = std::filesystem;
using test::Sh;

TEST_CASE("stylecost plans renders and describes each shipped robot with --robot") {
  const fs::path dir = fs::temp_directory_path() / "stylecost_cli_robots";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string traj = (dir / "p.json").string();
  auto r = Sh("plan carry --robot panda --instance left_to_right -o " + traj);
  INFO(r.out);
  REQUIRE(r.code == 0);
  const TrajectoryFile f = ReadTrajectoryFile(traj);
  CHECK(f.joint_names.front() == "joint1");
  CHECK(f.provenance["robot"] == "panda");
  // simulate and render take the robot from the file.
  r = Sh("simulate " + traj);
  INFO(r.out);
  CHECK(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("tracked"));
  r = Sh("render " + traj + " -o " + (dir / "p.png").string() + " -q");
  CHECK(r.code == 0);
  CHECK(fs::file_size(dir / "p.png") > 1000);
  // Another robot than the trajectory's is refused by its joints.
  r = Sh("simulate " + traj + " --robot ur5e");
  CHECK(r.code == 2);
  CHECK_THAT(r.out, Catch::Contains("joint_names"));

  r = Sh("check-model place --robot ur5e");
  INFO(r.out);
  CHECK(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("6 joints") && Catch::Contains("robot: ur5e") &&
                        Catch::Contains("arm shape upper_arm_g (capsule, body upper_arm_link)") &&
                        Catch::Contains("end effector: on body wrist_3_link"));
  CHECK_THAT(r.out, !Catch::Contains("missing:"));

  // generate records the robot whose joint angles it writes; the file plans on it.
  const std::string gen = (dir / "gen.yaml").string();
  r = Sh("generate handover -n 2 --robot ur5e -o " + gen);
  REQUIRE(r.code == 0);
  CHECK_THAT(ReadFile(gen), Catch::Contains("robot: ur5e"));
  r = Sh("plan " + gen + " --robot ur5e -q");
  INFO(r.out);
  CHECK(r.code == 0);
  r = Sh("plan " + gen + " -q");  // the Jaco: the lists are the UR5e's
  CHECK(r.code == 2);
  CHECK_THAT(r.out, Catch::Contains("these joint angles are robot ur5e's"));

  // Errors: exit 2, what is wrong.
  r = Sh("plan carry --robot ur3");
  CHECK(r.code == 2);
  CHECK_THAT(r.out, Catch::Contains("robot 'ur3' is not a shipped robot (jaco7, panda, ur5e)"));
  std::ofstream(dir / "bad.yaml") << "model: panda.xml\nhands: 2\n";
  r = Sh("check-model carry --robot " + (dir / "bad.yaml").string());
  CHECK(r.code == 2);
  CHECK_THAT(r.out, Catch::Contains("bad.yaml:2: hands: unknown key"));
  fs::remove_all(dir);
}

TEST_CASE("check-model reports the motors a URDF robot is missing") {
  const fs::path dir = fs::temp_directory_path() / "stylecost_cli_urdf";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "arm.urdf") << R"(<?xml version="1.0"?>
<robot name="two">
  <link name="base_link"/>
  <link name="l1"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.1"/><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="l2"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.2"/><geometry><sphere radius="0.04"/></geometry></collision></link>
  <joint name="a1" type="revolute"><parent link="base_link"/><child link="l1"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="40" velocity="2"/></joint>
  <joint name="a2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0 0.2"/>
    <axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="40" velocity="2"/></joint>
</robot>
)";
  std::ofstream(dir / "arm.yaml")
      << "model: arm.urdf\nend_effector: {body: l2, pos: [0, 0, 0.3]}\n";
  const auto r = Sh("check-model carry --robot " + (dir / "arm.yaml").string());
  INFO(r.out);
  CHECK(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("2 joints") &&
                        Catch::Contains("missing: a motor on joint a1") &&
                        Catch::Contains("arm shape") && Catch::Contains("(sphere, body l1)"));
  fs::remove_all(dir);
}

namespace {

// A binary STL of the box [-a, a] x [-a, a] x [0, len] (12 triangles), header byte `tag`.
std::string BoxStl(double a, double len, char tag) {
  const float v[8][3] = {{float(-a), float(-a), 0},
                         {float(a), float(-a), 0},
                         {float(a), float(a), 0},
                         {float(-a), float(a), 0},
                         {float(-a), float(-a), float(len)},
                         {float(a), float(-a), float(len)},
                         {float(a), float(a), float(len)},
                         {float(-a), float(a), float(len)}};
  const int quads[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                           {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  std::string out(80, tag);
  auto put = [&out](const void* p, size_t n) { out.append(static_cast<const char*>(p), n); };
  const uint32_t n = 12;
  put(&n, 4);
  for (const auto& q : quads)
    for (const auto& t :
         {std::array<int, 3>{q[0], q[1], q[2]}, std::array<int, 3>{q[0], q[2], q[3]}}) {
      const float normal[3] = {0, 0, 0};
      put(normal, 12);
      for (int k : t) put(v[k], 12);
      const uint16_t attr = 0;
      put(&attr, 2);
    }
  return out;
}

}  // namespace

TEST_CASE(
    "A vendor URDF with package mesh paths loads with meshdir and its hash follows the mesh") {
  const fs::path dir = test::TempDir("stylecost_cli_urdf_mesh");
  fs::create_directories(dir / "urdf");
  fs::create_directories(dir / "meshes" / "collision");
  test::WriteText(dir / "meshes" / "collision", "link.stl", BoxStl(0.03, 0.25, 0));
  test::WriteText(dir / "urdf", "arm.urdf", R"(<?xml version="1.0"?>
<robot name="vendor">
  <link name="base_link"/>
  <link name="l1"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.1"/><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="l2"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><mesh filename="package://vendor/meshes/collision/link.stl"/></geometry></collision></link>
  <joint name="a1" type="revolute"><parent link="base_link"/><child link="l1"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="40" velocity="2"/></joint>
  <joint name="a2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0 0.2"/>
    <axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="40" velocity="2"/></joint>
</robot>
)");
  const std::string ee = "model: urdf/arm.urdf\nend_effector: {body: l2, pos: [0, 0, 0.3]}\n";
  // Without meshdir MuJoCo looks beside the URDF and says so.
  test::WriteText(dir, "arm.yaml", ee);
  auto r = Sh("check-model carry --robot " + (dir / "arm.yaml").string());
  CHECK(r.code == 2);
  CHECK_THAT(r.out, Catch::Contains("arm.urdf") && Catch::Contains("link.stl"));
  // With it, the mesh is the link's convex hull.
  test::WriteText(dir, "arm.yaml", ee + "meshdir: meshes/collision\n");
  r = Sh("check-model carry --robot " + (dir / "arm.yaml").string());
  INFO(r.out);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("(convex, 8 vertices, body l2)"));
  const size_t at = r.out.find("fnv1a ");
  REQUIRE(at != std::string::npos);
  const std::string hash = r.out.substr(at, 22);
  // The same mesh with another header byte: the same shape, another robot hash.
  test::WriteText(dir / "meshes" / "collision", "link.stl", BoxStl(0.03, 0.25, 'x'));
  r = Sh("check-model carry --robot " + (dir / "arm.yaml").string());
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("(convex, 8 vertices, body l2)"));
  CHECK(r.out.find(hash) == std::string::npos);
  // Bad meshdir values name the field.
  test::WriteText(dir, "arm.yaml", ee + "meshdir: nowhere\n");
  r = Sh("check-model carry --robot " + (dir / "arm.yaml").string());
  CHECK(r.code == 2);
  CHECK_THAT(r.out, Catch::Contains("arm.yaml:3: meshdir: no such folder"));
  fs::remove_all(dir);
}

TEST_CASE("A 6-DOF neural cost trains saves loads and plans") {
  const fs::path dir = fs::temp_directory_path() / "stylecost_cli_ur5e_neural";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string cost = (dir / "sad.json").string();
  auto r =
      Sh("train --style sad --cost neural --labels 8 --robot ur5e --tasks handover -o " + cost);
  INFO(r.out);
  REQUIRE(r.code == 0);
  r = Sh("plan handover --robot ur5e --cost " + cost + " --instance held_out_table_to_person -o " +
         (dir / "t.json").string());
  INFO(r.out);
  CHECK(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("success"));
  const TrajectoryFile f = ReadTrajectoryFile((dir / "t.json").string());
  CHECK(f.trajectory.waypoints.rows() == 6);
  // On the Jaco it is refused: the cost names its joints.
  r = Sh("plan handover --cost " + cost);
  CHECK(r.code == 2);
  CHECK_THAT(r.out, Catch::Contains("this cost was learned for joints [\"shoulder_pan\""));
  fs::remove_all(dir);
}

TEST_CASE("Label logs name their robot and pretrain executes them on it") {
  const fs::path dir = fs::temp_directory_path() / "stylecost_cli_robot_logs";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string panda = (dir / "sad_panda.json").string();
  const std::string jaco = (dir / "happy_jaco.json").string();
  auto r = Sh("train --style sad --labels 4 --robot panda --tasks handover -o " + panda);
  INFO(r.out);
  REQUIRE(r.code == 0);
  r = Sh("train --style happy --labels 4 --tasks handover -o " + jaco);
  REQUIRE(r.code == 0);
  CHECK_THAT(ReadFile(panda + ".labels.jsonl"), Catch::Contains("\"robot\":\"panda\""));
  CHECK_THAT(ReadFile(jaco + ".labels.jsonl"), Catch::Contains("\"robot\":\"jaco7\""));
  // One body per arm: the Panda's motions are not the Jaco's, though both have 7 joints.
  r = Sh("pretrain " + panda + ".labels.jsonl " + jaco + ".labels.jsonl --neural-steps 20 -o " +
         (dir / "body.json").string());
  CHECK(r.code == 2);
  CHECK_THAT(r.out, Catch::Contains("a body is learned on one arm"));
  CHECK_FALSE(fs::exists(dir / "body.json"));
  r = Sh("pretrain " + panda + ".labels.jsonl --neural-steps 20 -o " +
         (dir / "body.json").string());
  INFO(r.out);
  CHECK(r.code == 0);
  CHECK(fs::exists(dir / "body.json"));
  fs::remove_all(dir);
}
