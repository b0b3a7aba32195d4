#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/world_io.h"
#include "tasks/robot_file.h"
#include "tests/test_util.h"

using namespace stylecost;

TEST_CASE("Shipped scenes load with the 7-DOF arm, obstacles and self-collision pairs") {
  for (const char* s : {"carry", "place", "handover"}) {
    const auto model = LoadScene(test::ScenePath(s));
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

TEST_CASE("Model errors name the file and what is wrong, and write no log file") {
  const std::string data = STYLECOST_TEST_DATA;
  CHECK_THROWS_WITH(MujocoModel::Load(data + "/missing.xml"),
                    Catch::Contains("missing.xml: model file not found"));
  CHECK_THROWS_WITH(LoadScene(data + "/broken.xml"),
                    Catch::Contains("broken.xml:4: not a valid XML file"));
  CHECK_THROWS_WITH(MujocoModel::Load(data + "/broken.xml"),
                    Catch::Contains("broken.xml: MuJoCo could not load the model") &&
                        Catch::Contains("Line number=4"));
  CHECK_THROWS_WITH(LoadScene(data + "/box_arm.xml"),
                    Catch::Contains("box_arm.xml:6: geom boxy: collision shapes on the arm must "
                                    "be capsules"));
  CHECK_FALSE(std::filesystem::exists("MUJOCO_LOG.TXT"));
}

TEST_CASE("The world files of core's tests equal the worlds sim builds from the shipped scenes") {
  // tests/data/worlds/*.json: regenerate with `stylecost check-model SCENE --save-world FILE`.
  for (const char* scene : {"carry", "place", "handover"}) {
    INFO(scene);
    const auto model = LoadScene(test::ScenePath(scene));
    const CollisionWorld file =
        ReadWorldFile(std::string(STYLECOST_TEST_DATA) + "/worlds/" + scene + ".json");
    CHECK(ToJson(file) == ToJson(model->world()));
    // Exact round trip: the file's doubles are the model's.
    CHECK(WorldFromJson(ToJson(model->world()), scene).robot.bodies[2].pose_in_parent.matrix() ==
          model->world().robot.bodies[2].pose_in_parent.matrix());
  }
  nlohmann::json bad = ToJson(LoadScene(test::ScenePath("carry"))->world());
  bad["robot"]["shapes"][1]["type"] = "torus";
  CHECK_THROWS_WITH(WorldFromJson(bad, "w.json"),
                    Catch::Contains("w.json.robot.shapes[1].type: expected sphere, capsule"));
}

TEST_CASE("Unnamed bodies and geoms on the arm get generated names, not a crash") {
  // The reproducer ../shared/repro/unnamed_arm_body.sh: `<body/>` (and an unnamed geom) in the
  // hand's payload file. MuJoCo accepts the model; mj_id2name returns NULL for them.
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "stylecost_unnamed_body";
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy(DefaultAssetsDir(), dir / "assets", fs::copy_options::recursive);
  const fs::path payload = dir / "assets/scenes/carry/payload.xml";
  std::ifstream in(payload);
  std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t at = xml.find("<mujoco>");
  REQUIRE(at != std::string::npos);
  xml.insert(at + 8,
             "<body/><geom type=\"sphere\" size=\"0.01\" pos=\"0 0 0.3\" group=\"3\"/>"
             "<body><geom type=\"sphere\" size=\"0.01\" pos=\"0 0 0.3\" group=\"3\"/></body>");
  std::ofstream(payload) << xml;
  const auto model = LoadScene((dir / "assets/scenes/carry/scene.xml").string());
  const CollisionWorld& w = model->world();
  CHECK(w.robot.dof() == 7);
  bool generated_body = false, generated_geom = false;
  // Welded to the hand, the unnamed body is folded into it: its geom names it.
  for (const auto& s : w.robot.shapes) generated_body |= s.body_name.rfind("body#", 0) == 0;
  for (const auto& s : w.robot.shapes) generated_geom |= s.name.rfind("geom#", 0) == 0;
  CHECK(generated_body);
  CHECK(generated_geom);
  CHECK(MjName(model->model(), 1 /* mjOBJ_BODY */, 0) == "world");
  fs::remove_all(dir);
}
