#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "tasks/robot_file.h"
#include "tests/test_util.h"

using namespace stylecost;

namespace {
const std::string kData = STYLECOST_TEST_DATA;
}

TEST_CASE("Shipped tasks split instances into train and held_out and resolve by IK") {
  for (const char* name : {"carry", "place", "handover"}) {
    const Task task = LoadTask(ResolveTaskPath(name));
    const auto model = LoadScene(task.scene_path);
    const auto inst = ResolveInstances(task, model->world());
    int train = 0, held = 0;
    KinematicsData kin;
    for (size_t i = 0; i < inst.size(); ++i) {
      train += inst[i].split == "train";
      held += inst[i].split == "held_out";
      const auto& spec = task.instances[i].goal;
      if (spec.ee) {
        kin.Compute(model->world().robot, inst[i].goal);
        CHECK((kin.EePose(model->world().robot).translation() - spec.ee->position).norm() < 1e-4);
      }
    }
    CHECK(train >= 3);
    CHECK(held >= 1);
  }
}

TEST_CASE("Task file errors name the file, the line and the field") {
  CHECK_THROWS_WITH(LoadTask(kData + "/unknown_key.yaml"),
                    Catch::Contains("unknown_key.yaml:7: instances.train[0].speed: unknown key"));
  CHECK_THROWS_WITH(LoadTask(kData + "/wrong_type.yaml"),
                    Catch::Contains("wrong_type.yaml:2: T: expected an integer, got 'ten'"));
  CHECK_THROWS_WITH(LoadTask(kData + "/nope.yaml"), Catch::Contains("nope.yaml: file not found"));
  const Task bad = LoadTask(kData + "/bad_joints.yaml");
  const auto model = LoadScene(bad.scene_path);
  CHECK_THROWS_WITH(ResolveInstances(bad, model->world()),
                    Catch::Contains("bad_joints.yaml:5: instances.held_out[0].start.joints: "
                                    "expected 7 joint values, got 3"));
  const Task far = LoadTask(kData + "/unreachable.yaml");
  const auto m2 = LoadScene(far.scene_path);
  CHECK_THROWS_WITH(ResolveInstances(far, m2->world()),
                    Catch::Contains("unreachable.yaml:6: instances.train[0].goal.ee: unreachable"));
  // The document itself (found by tools/fuzz/fuzz.sh's message audit: it was "FILE:1: : ...").
  const std::string dir = (std::filesystem::temp_directory_path() / "stylecost_task_doc").string();
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/list.yaml") << "- 1\n- 2\n";
  CHECK_THROWS_WITH(LoadTask(dir + "/list.yaml"),
                    Catch::Contains("list.yaml:1: (document): expected a mapping"));
  std::ofstream(dir + "/empty_key.yaml") << "T: 10\n\"\": 1\n\"\": 2\n";
  CHECK_THROWS_WITH(LoadTask(dir + "/empty_key.yaml"),
                    Catch::Contains("empty_key.yaml:3: \"\": duplicate key"));
}

TEST_CASE("The generator is reproducible from its seed and yields collision-free instances") {
  const Task task = LoadTask(ResolveTaskPath("place"));
  const auto model = LoadScene(task.scene_path);
  const auto a = GenerateInstances(task, model->world(), 8, 42);
  const auto b = GenerateInstances(task, model->world(), 8, 42);
  const auto c = GenerateInstances(task, model->world(), 8, 43);
  REQUIRE(a.size() == 8);
  for (size_t i = 0; i < a.size(); ++i) {
    CHECK((a[i].start - b[i].start).norm() == 0.0);
    CHECK((a[i].goal - b[i].goal).norm() == 0.0);
    CHECK(MujocoContacts(*model, a[i].start).empty());
    CHECK(MujocoContacts(*model, a[i].goal).empty());
  }
  CHECK((a[0].start - c[0].start).norm() > 1e-6);
}

TEST_CASE("Generated start and goal share a branch and IK restarts return the nearest solution") {
  // The Panda's tight limits split its carry solutions into many branches. Before: the goal's
  // IK from the start stalled at a limit and its first random restart won, so 59 of 100
  // instances moved a joint by over 3 rad (seed 1); now 20.
  const Task task = LoadTask(ResolveTaskPath("carry"));
  const auto model = LoadScene(task.scene_path, "panda");
  const auto inst = GenerateInstances(task, model->world(), 40, 1);
  REQUIRE(inst.size() == 40);
  int far = 0;
  for (const Instance& i : inst) far += (i.goal - i.start).cwiseAbs().maxCoeff() > 3.0;
  INFO(far << " of 40 move a joint by over 3 rad");
  CHECK(far <= 14);
  // Of the restarts' solutions, the nearest to the seed is returned: every solution found
  // is listed, and none is nearer than the one returned.
  CollisionChecker checker(model->world());
  EeTarget tg = task.generator.orientation;
  tg.position = 0.5 * (task.generator.goal_min + task.generator.goal_max);
  const Eigen::VectorXd seed = inst[0].start;
  std::mt19937_64 rng(7);
  IkOptions opt;
  opt.take_seed_branch = false;
  const IkResult r = SolveIk(&checker, tg, seed, &rng, opt);
  REQUIRE(r.success);
  REQUIRE(!r.solutions.empty());
  CHECK(static_cast<int>(r.solutions.size()) <= opt.candidates);
  const double got = (r.q - seed).cwiseAbs().maxCoeff();
  for (const Eigen::VectorXd& q : r.solutions) {
    CHECK(got <= (q - seed).cwiseAbs().maxCoeff());
    checker.SetConfiguration(q);
    KinematicsData kin;
    kin.Compute(model->world().robot, q);
    CHECK((kin.EePose(model->world().robot).translation() - tg.position).norm() < 1e-4);
    CHECK(checker.MinDistance(nullptr, 1e9) >= opt.min_clearance);
  }
}

namespace {

// A binary STL tetrahedron of edge scale s, its faces listed `copies` times (MuJoCo reads
// binary STL only).
std::string TetraStl(float s, int copies = 1) {
  const float v[4][3] = {{0, 0, 0}, {s, 0, 0}, {0, s, 0}, {0, 0, s}};
  const int f[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  std::string out(80, ' ');
  const uint32_t n = 4 * copies;
  out.append(reinterpret_cast<const char*>(&n), 4);
  for (int c = 0; c < copies; ++c)
    for (const auto& t : f) {
      const float normal[3] = {0, 0, 0};
      out.append(reinterpret_cast<const char*>(normal), 12);
      for (int k : t) out.append(reinterpret_cast<const char*>(v[k]), 12);
      out.append(2, '\0');
    }
  return out;
}

}  // namespace

TEST_CASE("The robot hash is memoized per file and follows an edited mesh in the same process") {
  const std::string dir = (std::filesystem::temp_directory_path() / "stylecost_hash_memo").string();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir + "/" + name, std::ios::binary) << text;
  };
  write("link.stl", TetraStl(0.05f));
  write("arm.xml", R"(<mujoco><asset><mesh name="m" file="link.stl"/></asset>
  <worldbody><body name="l1"><joint name="a1" axis="0 0 1" range="-3 3" limited="true"/>
    <geom type="mesh" mesh="m"/><site name="ee" pos="0 0 0.1"/></body></worldbody>
  <actuator><motor joint="a1"/></actuator></mujoco>
)");
  write("arm.yaml", "model: arm.xml\nend_effector: {site: ee}\n");
  const RobotSpec robot = ReadRobotFile(dir + "/arm.yaml");
  const std::string h1 = RobotHash(robot);
  CHECK(RobotHash(robot) == h1);
  // Another mesh (another size on disk too: a file's stamp is its size and mtime), then the
  // first again: each is seen without a new process.
  write("link.stl", TetraStl(0.07f, 2));
  const std::string h2 = RobotHash(robot);
  CHECK(h2 != h1);
  write("link.stl", TetraStl(0.05f));
  CHECK(RobotHash(robot) == h1);
  write("arm.yaml", "model: arm.xml\nend_effector: {site: ee}\n# edited\n");
  CHECK(RobotHash(ReadRobotFile(dir + "/arm.yaml")) != h1);
  std::filesystem::remove_all(dir);
}
