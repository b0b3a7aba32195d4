// The studio's API apart from HTTP (tools/studio/studio.h), and blends of learned costs: the
// blend is the weighted sum, with an exact gradient (the shared finite-difference checker).
#include "tools/studio/studio.h"

#include <catch2/catch.hpp>
#include <filesystem>

#include "core/error.h"
#include "core/gradient_check.h"
#include "core/interpolation.h"
#include "tasks/robot_file.h"
#include "tasks/task.h"
#include "tools/cli/command_util.h"

using namespace stylecost;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {
const std::string kData = std::string(STYLECOST_TEST_DATA) + "/learned_costs/";
const std::string kHes = kData + "trajectory_hesitant_bench11.cost.json";
const std::string kSad = kData + "neural_motion_sad_bench11.cost.json";
}  // namespace

TEST_CASE("A blend of learned costs is the weighted sum with an exact gradient") {
  const Task task = LoadTask(ResolveTaskPath("carry"));
  const auto model = LoadScene(task.scene_path);
  const RobotModel& robot = model->world().robot;
  const CostBlend blend = MakeCostBlend({kHes + ":0.7", kSad + ":0.3"}, robot, 2.0, task.T);
  const CostBlend hes = MakeCostBlend({kHes}, robot, 0.0, task.T);
  const CostBlend sad = MakeCostBlend({kSad}, robot, 0.0, task.T);
  const CostBlend ssd = MakeCostBlend({"ssd"}, robot, 1.0, task.T);
  const auto inst = ResolveInstances(task, model->world());
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0, 0.05);
  for (const Instance& i : inst) {
    Eigen::MatrixXd x = StraightLine(i.start, i.goal, task.T);
    for (int t = 1; t + 1 < task.T; ++t)
      for (int j = 0; j < x.rows(); ++j) x(j, t) += n(rng);
    Eigen::MatrixXd g, gh, gs, gq;
    const double v = blend.cost.Eval(x, &g);
    const double vh = hes.cost.Eval(x, &gh), vs = sad.cost.Eval(x, &gs), vq = ssd.cost.Eval(x, &gq);
    INFO(i.name);
    CHECK(v == Approx(0.7 * vh + 0.3 * vs + 2 * vq).epsilon(1e-12));
    CHECK((g - (0.7 * gh + 0.3 * gs + 2 * gq)).cwiseAbs().maxCoeff() < 1e-9 * (1 + g.norm()));
    const GradientCheck c = CheckCostGradient(blend.cost, x);
    INFO(c.Describe());
    CHECK(c.Passed(1e-5));
  }
  // Bad weights name the flag and the spec.
  CHECK_THROWS_WITH(MakeCostBlend({kHes + ":-0.5"}, robot, 1.0, task.T),
                    Catch::Contains("--cost: ") && Catch::Contains("weight >= 0, got '-0.5'"));
  CHECK_THROWS_WITH(MakeCostBlend({kData + "missing.json:0.5"}, robot, 1.0, task.T),
                    Catch::Contains("missing.json"));
}

TEST_CASE("The studio plans a blend from its weights and refuses bad ones by field") {
  StudioOptions o;
  o.tasks = {"carry"};
  o.costs = {kHes + ":0.5", kSad + ":0"};
  Studio studio(o);
  const json setup = studio.Setup();
  REQUIRE(setup["costs"].size() == 2);
  CHECK(setup["costs"][0]["name"] == "hesitant");
  CHECK(setup["costs"][1]["name"] == "sad");
  CHECK(setup["costs"][0]["weight"] == 0.5);
  CHECK(setup["exports"] == false);
  const StudioReply scene = studio.Scene("carry");
  REQUIRE(scene.status == 200);
  const int moving = static_cast<int>(scene.body["dynamic"].size());
  CHECK(moving > 5);
  CHECK(studio.Scene("nowhere").status == 404);

  json body = {{"task", "carry"},
               {"instance", "left_to_right"},
               {"weights", {{"hesitant", 0.5}}},
               {"seq", 1}};
  const StudioReply a = studio.Plan(body);
  REQUIRE(a.status == 200);
  CHECK(a.body["result"]["status"] == "success");
  CHECK(a.body["cost"] == "0.5 * style + 1 * ssd");  // one cost keeps the term name "style"
  CHECK(a.body["warm_start"] == false);
  const json& f = a.body["frames"];
  const int count = f["count"];
  // Frames at 30 per second over the 3 s motion and the 0.5 s hold.
  CHECK(count == 106);
  CHECK(f["pose"].size() == static_cast<size_t>(count * moving * 7));
  CHECK(a.body["ee_planned"].size() == static_cast<size_t>(3 * count));
  // Each pose's quaternion is a unit quaternion.
  for (int k = 0; k < count * moving; k += 37) {
    double s = 0;
    for (int c = 3; c < 7; ++c) s += std::pow(f["pose"][7 * k + c].get<double>(), 2);
    CHECK(s == Approx(1).margin(1e-4));
  }
  // Another weight: another motion, warm-started from the last optimum.
  body["weights"] = {{"hesitant", 0}, {"sad", 0.4}};
  body["seq"] = 3;
  const StudioReply b = studio.Plan(body);
  REQUIRE(b.status == 200);
  CHECK(b.body["cost"] == "0.4 * style + 1 * ssd");
  CHECK(b.body["warm_start"] == true);
  double moved = 0;
  for (size_t k = 0; k < f["pose"].size(); ++k)
    moved = std::max(
        moved, std::abs(f["pose"][k].get<double>() - b.body["frames"]["pose"][k].get<double>()));
  CHECK(moved > 1e-3);
  // An older request than the newest is not planned.
  body["seq"] = 2;
  const StudioReply old = studio.Plan(body);
  CHECK(old.status == 200);
  CHECK(old.body["superseded"] == true);
  CHECK_FALSE(old.body.contains("frames"));
  // Every weight 0: SSD alone.
  body.erase("seq");
  body["weights"] = json::object();
  CHECK(studio.Plan(body).body["cost"] == "1 * ssd");

  for (const auto& [patch, what] : std::vector<std::pair<json, std::string>>{
           {{{"weights", {{"hesitant", -1}}}}, "weights.hesitant: expected a number in [0, 100]"},
           {{{"weights", {{"hesitant", "much"}}}}, "weights.hesitant: expected a number"},
           {{{"weights", {{"happy", 1}}}}, "weights.happy: no such cost (the studio has: "},
           {{{"weights", 3}}, "weights: expected an object"},
           {{{"lambda", -2}}, "lambda: expected a number"},
           {{{"task", 7}}, "task: expected a task name"},
           {{{"instance", "x"}}, "instance: task carry has no instance 'x'"},
           {{{"seq", 1.5}}, "seq: expected an integer"}}) {
    json bad = body;
    bad.update(patch);
    const StudioReply r = studio.Plan(bad);
    INFO(patch.dump() << " -> " << r.body.dump());
    CHECK(r.status >= 400);
    CHECK_THAT(r.body.value("error", ""), Catch::Contains(what));
  }
  const StudioReply e = studio.Export(body);
  CHECK(e.status == 409);
  CHECK_THAT(e.body["error"].get<std::string>(), Catch::Contains("--out"));
}

TEST_CASE("The studio names sliders by file stem when two costs share a style") {
  StudioOptions o;
  o.tasks = {"handover"};
  o.costs = {kSad, kSad + ":0.2"};
  const Studio studio(o);
  const json c = studio.Setup()["costs"];
  REQUIRE(c.size() == 2);
  CHECK(c[0]["name"] == "neural_motion_sad_bench11");
  CHECK(c[1]["name"] == "neural_motion_sad_bench11_2");
  StudioOptions bad = o;
  bad.costs = {kData + "none.cost.json"};
  CHECK_THROWS_WITH(Studio(bad), Catch::Contains("none.cost.json"));
  bad.costs = {kHes};
  bad.fps = 0;
  CHECK_THROWS_WITH(Studio(bad), Catch::Contains("--fps"));
}
