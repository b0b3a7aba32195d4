#include <catch2/catch.hpp>
#include <filesystem>

#include "core/error.h"
#include "tests/test_util.h"

using namespace stylecost;

TEST_CASE("Shipped scenes load with the 7-DOF arm, obstacles and self-collision pairs") {
  for (const char* s : {"carry", "place", "handover"}) {
    const auto model = MujocoModel::Load(test::ScenePath(s));
    const CollisionWorld& w = model->world();
    CHECK(w.robot.dof() == 7);
    CHECK(w.robot.base_position.z() == Approx(0.75));
    CHECK(w.obstacles.size() >= 3);  // table, base, task objects
    int self = 0;
    for (const auto& p : w.pairs) self += w.IsArmShape(p[1]);
    CHECK(self > 5);
    // The home posture is collision-free by MuJoCo's own check in the place and handover scenes.
    if (std::string(s) != "carry") CHECK(MujocoContacts(*model, w.robot.home).empty());
  }
}

TEST_CASE("FCL and MuJoCo agree on which configurations collide") {
  const auto model = MujocoModel::Load(test::ScenePath("place"));
  CollisionChecker checker(model->world());
  std::mt19937_64 rng(9);
  int agree = 0, n = 0, colliding = 0;
  for (int i = 0; i < 300; ++i) {
    const Eigen::VectorXd q = test::RandomConfiguration(model->world().robot, &rng);
    checker.SetConfiguration(q);
    const double d = checker.MinDistance(nullptr);
    if (std::abs(d) < 2e-3) continue;  // too close to call for either
    const bool fcl_hit = d < 0;
    const bool mj_hit = !MujocoContacts(*model, q).empty();
    agree += fcl_hit == mj_hit;
    colliding += mj_hit;
    ++n;
  }
  CHECK(colliding > 20);
  CHECK(agree == n);
}

TEST_CASE("Model errors name the file and what is wrong, and write no log file") {
  const std::string data = STYLECOST_TEST_DATA;
  CHECK_THROWS_WITH(MujocoModel::Load(data + "/missing.xml"),
                    Catch::Contains("missing.xml: model file not found"));
  CHECK_THROWS_WITH(MujocoModel::Load(data + "/broken.xml"),
                    Catch::Contains("broken.xml: MuJoCo could not load the model") &&
                        Catch::Contains("Line number=4"));
  CHECK_THROWS_WITH(MujocoModel::Load(data + "/box_arm.xml"),
                    Catch::Contains("geom boxy: collision shapes on the arm must be capsules"));
  CHECK_FALSE(std::filesystem::exists("MUJOCO_LOG.TXT"));
}
