// Mesh collision geometry (issue 26): an arm whose links are convex meshes, written by the test,
// loads with MuJoCo's convex hulls, plans around an obstacle, and its FCL distances agree with
// MuJoCo's contacts; the hulls' lower bounds never exceed the distance.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "core/collision/collision.h"
#include "core/planning/optimizer.h"
#include "core/world_io.h"
#include "tasks/robot_file.h"
#include "tests/test_util.h"

using namespace stylecost;
namespace fs = std::filesystem;

namespace {

// Vertices of an n-sided prism of circumradius r from z = 0 to z = len, tapered to `top` times
// the radius at the far end (MJCF "x y z ..." list).
std::string Prism(int n, double r, double len, double top) {
  std::ostringstream os;
  for (int end = 0; end < 2; ++end)
    for (int i = 0; i < n; ++i) {
      const double a = 2 * M_PI * (i + 0.5 * end) / n, rr = end ? top * r : r;
      os << rr * std::cos(a) << " " << rr * std::sin(a) << " " << end * len << " ";
    }
  return os.str();
}

// A 4-joint arm of convex links (a hexagonal, an octagonal and a pentagonal prism and a box
// hull) on a post scene: a table and a post to plan around.
std::string MeshArm() {
  return R"(<mujoco model="mesharm">
  <compiler angle="radian"/>
  <asset>
    <mesh name="m1" vertex=")" +
         Prism(6, 0.05, 0.2, 1.0) + R"("/>
    <mesh name="m2" vertex=")" +
         Prism(8, 0.04, 0.3, 0.8) + R"("/>
    <mesh name="m3" vertex=")" +
         Prism(5, 0.035, 0.3, 0.9) + R"("/>
    <mesh name="m4" vertex="-0.03 -0.02 0  0.03 -0.02 0  0.03 0.02 0  -0.03 0.02 0
                             -0.02 -0.02 0.1  0.02 -0.02 0.1  0.02 0.02 0.1  -0.02 0.02 0.1"/>
  </asset>
  <worldbody>
    <body name="l1" pos="0 0 0">
      <joint name="a1" axis="0 0 1" range="-3 3" limited="true"/>
      <geom name="g1" type="mesh" mesh="m1"/>
      <body name="l2" pos="0 0 0.2">
        <joint name="a2" axis="0 1 0" range="-2 2" limited="true"/>
        <geom name="g2" type="mesh" mesh="m2"/>
        <body name="l3" pos="0 0 0.3">
          <joint name="a3" axis="0 1 0" range="-2.5 2.5" limited="true"/>
          <geom name="g3" type="mesh" mesh="m3"/>
          <body name="l4" pos="0 0 0.3">
            <joint name="a4" axis="0 1 0" range="-2 2" limited="true"/>
            <geom name="g4" type="mesh" mesh="m4"/>
            <site name="ee" pos="0 0 0.1"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="a1" gear="40"/><motor joint="a2" gear="40"/>
    <motor joint="a3" gear="20"/><motor joint="a4" gear="10"/>
  </actuator>
</mujoco>
)";
}

const char* kPostScene = R"(<mujoco model="post">
  <worldbody>
    <geom name="floor" type="plane" size="2 2 0.1" contype="0" conaffinity="0"/>
    <geom name="table" type="box" pos="0 0 -0.025" size="0.8 0.8 0.025"/>
    <geom name="post" type="box" pos="0.35 0 0.25" size="0.04 0.04 0.25"/>
    <body name="robot_mount" pos="0 0 0.05"/>
  </worldbody>
</mujoco>
)";

struct MeshArmFixture {
  fs::path dir = test::TempDir("stylecost_mesh_arm");
  std::shared_ptr<const MujocoModel> model;
  MeshArmFixture() {
    test::WriteText(dir, "arm.xml", MeshArm());
    test::WriteText(dir, "arm.yaml", "model: arm.xml\nhome: [0, 0.5, 0.8, 0.5]\n");
    test::WriteText(dir, "post.xml", kPostScene);
    model = LoadScene((dir / "post.xml").string(), (dir / "arm.yaml").string());
  }
  ~MeshArmFixture() { fs::remove_all(dir); }
};

}  // namespace

TEST_CASE("Mesh geoms on the arm become MuJoCo's convex hulls") {
  MeshArmFixture f;
  const CollisionWorld& w = f.model->world();
  REQUIRE(w.robot.shapes.size() == 4);
  const size_t sides[] = {6, 8, 5, 4};
  for (int i = 0; i < 4; ++i) {
    const Shape& s = w.robot.shapes[i];
    INFO(s.name);
    REQUIRE(s.type == Shape::Type::kConvex);
    REQUIRE(s.hull);
    CHECK(s.hull->vertices.size() == 2 * sides[i]);
    // A prism's hull: 2 caps of n - 2 triangles, 2 triangles for each of n sides.
    CHECK(s.hull->faces.size() == 2 * (sides[i] - 2) + 2 * sides[i]);
    CHECK(s.hull->normals.size() == s.hull->faces.size());
    for (const Eigen::Vector3d& v : s.hull->vertices) CHECK(v.norm() <= s.BoundingRadius());
  }
  // A world file keeps the hulls exactly.
  const CollisionWorld back = WorldFromJson(ToJson(w), "round trip");
  CHECK(ToJson(back) == ToJson(w));
  CHECK(back.robot.shapes[1].hull->vertices == w.robot.shapes[1].hull->vertices);
}

TEST_CASE("FCL distances of convex links agree with MuJoCo's contacts and never undercut bounds") {
  MeshArmFixture f;
  const CollisionWorld& w = f.model->world();
  CollisionChecker checker(w);
  std::map<std::pair<std::string, std::string>, int> pair_of;
  for (size_t p = 0; p < w.pairs.size(); ++p) {
    const std::string s1 = w.shape(w.pairs[p][0]).name, s2 = w.shape(w.pairs[p][1]).name;
    pair_of[{s1, s2}] = pair_of[{s2, s1}] = static_cast<int>(p);
  }
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> cap_of(-0.05, 0.3);
  int agree = 0, n = 0, colliding = 0, shallow = 0, within = 0, capped = 0;
  for (int i = 0; i < 800; ++i) {
    const Eigen::VectorXd q = test::RandomConfiguration(w.robot, &rng);
    checker.SetConfiguration(q);
    // Which configurations collide: FCL and MuJoCo agree away from contact.
    const double d = checker.MinDistance(nullptr);
    if (std::abs(d) > 2e-3) {
      const bool mj_hit = !MujocoContacts(*f.model, q).empty();
      agree += (d < 0) == mj_hit;
      colliding += mj_hit;
      ++n;
    }
    // Depths of shallow contacts agree to 1 mm (MuJoCo's deepest contact of each pair).
    std::map<int, double> deepest;
    for (const MujocoContact& c : MujocoContactList(*f.model, q)) {
      const auto it = pair_of.find({c.geom1, c.geom2});
      REQUIRE(it != pair_of.end());
      auto [at, fresh] = deepest.emplace(it->second, c.dist);
      if (!fresh) at->second = std::min(at->second, c.dist);
    }
    for (const auto& [pair, dist] : deepest) {
      if (dist < -0.01) continue;
      ++shallow;
      const double e = std::abs(checker.Distance(pair).distance - dist);
      within += e <= 1e-3;
      INFO(w.PairName(pair) << ": FCL " << checker.Distance(pair).distance << ", MuJoCo " << dist);
      CHECK(e <= 2e-3);
    }
    // A capped pair is at least the cap apart; the bound is never above the distance.
    for (int p = 0; p < static_cast<int>(w.pairs.size()); ++p) {
      const double full = checker.Distance(p).distance;
      double lb = 0;
      const PairDistance c = checker.Distance(p, cap_of(rng), &lb);
      if (!c.capped) continue;
      ++capped;
      INFO(w.PairName(p) << ": distance " << full << ", bound " << lb);
      CHECK(full >= c.distance);
      CHECK(lb <= full + 1e-4 * std::max(0.01, std::abs(full)));
    }
  }
  CHECK(colliding > 20);
  CHECK(agree == n);
  CHECK(shallow > 20);
  CHECK(within >= 0.95 * shallow);
  CHECK(capped > 100);
}

TEST_CASE("An arm of convex links plans around an obstacle") {
  MeshArmFixture f;
  const CollisionWorld& w = f.model->world();
  // From one side of the post to the other: the straight line hits it.
  const Eigen::Vector4d a(0.8, 0.9, 0.6, 0.3), b(-0.8, 0.9, 0.6, 0.3);
  Eigen::MatrixXd line(4, 10);
  for (int t = 0; t < 10; ++t) line.col(t) = a + (b - a) * t / 9.0;
  REQUIRE(CheckPathWithMujoco(*f.model, line, 10).colliding_points > 0);
  Planner planner(w, PlannerOptions{});
  Trajectory traj;
  const SolveResult r = planner.Plan(test::Ssd(), a, b, 10, 3.0, "mesh", &traj);
  INFO(r.message);
  CHECK(r.ok());
  CHECK(CheckPathWithMujoco(*f.model, traj.waypoints, 20).colliding_points == 0);
}

TEST_CASE("Hull-sphere pairs of the mesh arm equal the exact distance where they are apart") {
  // The handover scene's payload spheres against the arm's hulls, on the configurations
  // bench-distances draws (seed 1): libccd's GJK once reported +14.7 mm here for a pair whose
  // exact distance is -6.5 mm.
  fs::path dir = test::TempDir("stylecost_mesh_arm_handover");
  test::WriteText(dir, "arm.xml", MeshArm());
  test::WriteText(dir, "arm.yaml", "model: arm.xml\nhome: [0, 0.5, 0.8, 0.5]\n");
  const auto model = LoadScene(test::ScenePath("handover"), (dir / "arm.yaml").string());
  const CollisionWorld& w = model->world();
  CollisionChecker checker(w);
  std::mt19937_64 rng(1);
  int apart = 0, touching = 0;
  for (int i = 0; i < 2000; ++i) {
    checker.SetConfiguration(test::RandomConfiguration(w.robot, &rng));
    for (int p = 0; p < static_cast<int>(w.pairs.size()); ++p) {
      const Shape& a = w.shape(w.pairs[p][0]);
      const Shape& b = w.shape(w.pairs[p][1]);
      if (a.type != Shape::Type::kConvex || b.type != Shape::Type::kSphere) continue;
      const Eigen::Vector3d c = checker.shape_pose(w.pairs[p][0]).inverse() *
                                checker.shape_pose(w.pairs[p][1]).translation();
      const double exact = test::HullPointDistance(*a.hull, c) - b.size[0];
      if (exact > 0.1) continue;
      const double d = checker.Distance(p).distance;
      INFO(w.PairName(p) << " at configuration " << i << ": checker " << d << ", exact " << exact);
      if (exact > 1e-6) {
        CHECK(d <= exact + 1e-6);
        CHECK(d >= exact - 0.02);  // the separating-axis fallback is conservative, not exact
        ++apart;
      } else {
        CHECK(d <= exact + 1e-9);
        ++touching;
      }
    }
  }
  CHECK(apart > 200);
  CHECK(touching > 20);
  fs::remove_all(dir);
}
