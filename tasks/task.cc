#include "tasks/task.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/file_util.h"
#include "core/trajectory.h"
#include "tasks/yaml_util.h"

namespace fs = std::filesystem;

namespace stylecost {

std::string DefaultAssetsDir() { return STYLECOST_ASSETS_DIR; }
std::string DefaultTasksDir() { return STYLECOST_TASKS_DIR; }

std::string SceneReference(const std::string& scene_path, const std::string& file_path) {
  namespace fs = std::filesystem;
  const fs::path scene = fs::absolute(scene_path).lexically_normal();
  const fs::path shipped = fs::absolute(DefaultAssetsDir() + "/scenes").lexically_normal();
  const fs::path rel = scene.lexically_relative(shipped);
  if (!rel.empty() && rel.begin()->string() != ".." && std::distance(rel.begin(), rel.end()) == 2 &&
      rel.filename() == "scene.xml")
    return rel.begin()->string();
  const fs::path dir = fs::absolute(file_path).parent_path();
  return scene.lexically_relative(dir).string();
}

std::string ResolveSceneReference(const std::string& ref, const std::string& file_path) {
  namespace fs = std::filesystem;
  if (ref.find('/') == std::string::npos && fs::path(ref).extension() != ".xml")
    return DefaultAssetsDir() + "/scenes/" + ref + "/scene.xml";
  fs::path p(ref);
  if (p.is_relative()) p = fs::absolute(file_path).parent_path() / p;
  p = p.lexically_normal();
  if (!PathExists(p)) {
    // An absolute path into another checkout's shipped scenes: the same scene here.
    const std::string s = p.string();
    const size_t at = s.rfind("/assets/scenes/");
    if (at != std::string::npos && fs::path(s).filename() == "scene.xml") {
      const std::string name = fs::path(s).parent_path().filename().string();
      const std::string here = DefaultAssetsDir() + "/scenes/" + name + "/scene.xml";
      if (PathExists(here)) return here;
    }
  }
  return p.string();
}

std::string ResolveTaskPath(const std::string& s) {
  if (s.find('/') == std::string::npos && s.find(".yaml") == std::string::npos)
    return DefaultTasksDir() + "/" + s + ".yaml";
  return s;
}

namespace {

EeTarget ParseOrientation(const YamlReader& y, const YAML::Node& n, const std::string& key,
                          EeTarget t) {
  if (y.Has(n, "quat") && y.Has(n, "direction"))
    y.Fail(n, key, "give either quat or direction, not both");
  if (y.Has(n, "quat")) {
    const Eigen::VectorXd q = y.Vector(n["quat"], key + ".quat", 4);
    if (q.norm() < 1e-9)
      y.Fail(n["quat"], key + ".quat", "expected a non-zero quaternion (w, x, y, z)");
    t.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
  } else if (y.Has(n, "direction")) {
    const Eigen::VectorXd d = y.Vector(n["direction"], key + ".direction", 3);
    if (d.norm() < 1e-9) y.Fail(n["direction"], key + ".direction", "expected a non-zero vector");
    t.direction = Eigen::Vector3d(d.normalized());
  }
  return t;
}

PoseSpec ParsePose(const YamlReader& y, const YAML::Node& n, const std::string& key) {
  y.ExpectMap(n, key, {"joints", "ee"});
  PoseSpec p;
  p.where = y.path() + ":" + std::to_string(n.Mark().line + 1) + ": " + key;
  if (y.Has(n, "joints") == y.Has(n, "ee"))
    y.Fail(n, key, "expected exactly one of 'joints' (radians) or 'ee' (end-effector pose)");
  if (y.Has(n, "joints") && n["joints"].IsMap()) {
    for (const auto& kv : n["joints"]) {
      const std::string robot = kv.first.as<std::string>();
      p.joints_by_robot[robot] = y.Vector(kv.second, key + ".joints." + robot);
    }
    if (p.joints_by_robot.empty())
      y.Fail(n["joints"], key + ".joints", "expected joint angles for at least one robot");
  } else if (y.Has(n, "joints")) {
    p.joints = y.Vector(n["joints"], key + ".joints");
  } else {
    const YAML::Node e = n["ee"];
    y.ExpectMap(e, key + ".ee", {"position", "quat", "direction"});
    EeTarget t;
    t.position = y.Vector(y.Required(e, key + ".ee", "position"), key + ".ee.position", 3);
    p.ee = ParseOrientation(y, e, key + ".ee", t);
  }
  return p;
}

}  // namespace

Task LoadTask(const std::string& path, const std::string& assets_dir) {
  YamlReader y(path);
  const YAML::Node& r = y.root();
  y.ExpectMap(r, "", {"scene", "robot", "T", "duration", "instances", "generator", "description"});
  Task task;
  task.file = path;
  task.name = fs::path(path).stem().string();
  const YAML::Node scene = y.Required(r, "", "scene");
  task.scene = y.String(scene, "scene");
  if (task.scene.size() > 4 && task.scene.substr(task.scene.size() - 4) == ".xml") {
    const fs::path p = fs::path(task.scene).is_absolute()
                           ? fs::path(task.scene)
                           : fs::path(path).parent_path() / task.scene;
    task.scene_path = p.string();
  } else {
    task.scene_path = assets_dir + "/scenes/" + task.scene + "/scene.xml";
  }
  if (!PathExists(task.scene_path))
    y.Fail(scene, "scene",
           "no scene '" + Excerpt(task.scene) + "' (looked for " + Excerpt(task.scene_path, 200) +
               "); expected carry, place, handover or a path to an .xml file");
  if (y.Has(r, "robot")) {
    task.robot = y.String(r["robot"], "robot");
    if (task.robot.empty()) y.Fail(r["robot"], "robot", "expected a robot's name");
  }
  if (y.Has(r, "T")) {
    task.T = y.Integer(r["T"], "T");
    if (task.T < 3 || task.T > kMaxWaypoints)
      y.Fail(r["T"], "T",
             "expected an integer in [3, " + std::to_string(kMaxWaypoints) + "], got " +
                 std::to_string(task.T));
  }
  if (y.Has(r, "duration")) {
    task.duration = y.Number(r["duration"], "duration");
    if (!(task.duration > 0) || !(task.duration <= kMaxDuration))
      y.Fail(r["duration"], "duration",
             "expected a positive number of seconds <= " +
                 std::to_string(static_cast<int>(kMaxDuration)));
  }
  if (y.Has(r, "instances")) {
    const YAML::Node inst = r["instances"];
    y.ExpectMap(inst, "instances", {"train", "held_out"});
    std::set<std::string> names;
    for (const char* split : {"train", "held_out"}) {
      if (!y.Has(inst, split)) continue;
      const YAML::Node list = inst[split];
      const std::string lk = std::string("instances.") + split;
      if (!list.IsSequence()) y.Fail(list, lk, "expected a list of instances");
      for (size_t i = 0; i < list.size(); ++i) {
        const std::string k = lk + "[" + std::to_string(i) + "]";
        const YAML::Node it = list[i];
        y.ExpectMap(it, k, {"name", "start", "goal"});
        InstanceSpec s;
        s.split = split;
        s.name = y.String(y.Required(it, k, "name"), k + ".name");
        if (!names.insert(s.name).second)
          y.Fail(it["name"], k + ".name",
                 "duplicate instance name '" + s.name +
                     "' (names must be unique across train and held_out)");
        s.start = ParsePose(y, y.Required(it, k, "start"), k + ".start");
        s.goal = ParsePose(y, y.Required(it, k, "goal"), k + ".goal");
        task.instances.push_back(s);
      }
    }
  }
  if (y.Has(r, "generator")) {
    const YAML::Node g = r["generator"];
    y.ExpectMap(g, "generator", {"start", "goal", "orientation"});
    auto box = [&](const char* which, Eigen::Vector3d* lo, Eigen::Vector3d* hi) {
      const std::string k = std::string("generator.") + which;
      const YAML::Node b = y.Required(g, "generator", which);
      y.ExpectMap(b, k, {"min", "max"});
      *lo = y.Vector(y.Required(b, k, "min"), k + ".min", 3);
      *hi = y.Vector(y.Required(b, k, "max"), k + ".max", 3);
      if (((*hi) - (*lo)).minCoeff() < 0) y.Fail(b, k, "expected min <= max in every coordinate");
    };
    box("start", &task.generator.start_min, &task.generator.start_max);
    box("goal", &task.generator.goal_min, &task.generator.goal_max);
    if (y.Has(g, "orientation")) {
      y.ExpectMap(g["orientation"], "generator.orientation", {"quat", "direction"});
      task.generator.orientation =
          ParseOrientation(y, g["orientation"], "generator.orientation", {});
    }
    task.generator.defined = true;
    task.generator.where = path + ":" + std::to_string(g.Mark().line + 1) + ": generator";
  }
  return task;
}

namespace {

// The joint angles a pose gives for this robot: a plain list is the task's robot's (or any arm
// a scene holds itself: robot.name empty), a map names each robot.
std::optional<Eigen::VectorXd> JointsFor(const PoseSpec& p, const RobotModel& robot,
                                         const std::string& task_robot, std::string* where) {
  *where = p.where + ".joints";
  if (!p.joints_by_robot.empty()) {
    const auto it = p.joints_by_robot.find(robot.name);
    if (it == p.joints_by_robot.end()) {
      std::string given;
      for (const auto& kv : p.joints_by_robot) given += (given.empty() ? "" : ", ") + kv.first;
      throw InputError(p.where + ".joints: no joint angles for robot " + robot.name +
                       " (given for " + given + "); add " + robot.name +
                       ": [...] or give an ee pose");
    }
    *where += "." + robot.name;
    return it->second;
  }
  if (!p.joints) return std::nullopt;
  if (!robot.name.empty() && robot.name != task_robot)
    throw InputError(p.where + ".joints: these joint angles are robot " + task_robot +
                     "'s (the task's robot); for robot " + robot.name + " write joints: {" +
                     task_robot + ": [...], " + robot.name + ": [...]} or give an ee pose");
  return p.joints;
}

Eigen::VectorXd ResolvePose(const PoseSpec& p, CollisionChecker* checker,
                            const Eigen::VectorXd& seed, std::mt19937_64* rng, const IkOptions& ik,
                            const std::string& task_robot) {
  const RobotModel& robot = checker->world().robot;
  std::string where;
  if (const std::optional<Eigen::VectorXd> q = JointsFor(p, robot, task_robot, &where)) {
    if (q->size() != robot.dof())
      throw InputError(where + ": expected " + std::to_string(robot.dof()) + " joint values, got " +
                       std::to_string(q->size()));
    robot.CheckLimits(*q, where);
    checker->SetConfiguration(*q);
    const auto close = checker->PairsCloserThan(0.0);
    if (!close.empty()) {
      std::string m = where + ": configuration is in collision:";
      for (const auto& c : close) m += " " + c + ";";
      throw InputError(m);
    }
    return *q;
  }
  const IkResult r = SolveIk(checker, *p.ee, seed, rng, ik);
  if (!r.success) throw InputError(p.where + ".ee: " + r.message);
  return r.q;
}

// Start and goal hand poses by IK: the start from `home`, the goal from the start. A goal off
// the start's branch (IK from the start along the hand's line failed: only a restart reached
// it) makes a long, contorted move; then other start solutions are tried, and the first whose
// goal is on its branch wins, else the one with the smallest largest joint change (the Panda's
// generated carry instances: 59 of 100 moved a joint by over 3 rad before, 20 now).
bool SolveEndpoints(CollisionChecker* checker, const EeTarget& ts, const EeTarget& tg,
                    const Eigen::VectorXd& home, std::mt19937_64* rng, const IkOptions& ik,
                    IkResult* start, IkResult* goal) {
  *start = SolveIk(checker, ts, home, rng, ik);
  if (!start->success) return false;
  *goal = SolveIk(checker, tg, start->q, rng, ik);
  if (goal->success && goal->on_seed_branch) return true;
  IkOptions more = ik;
  more.take_seed_branch = false;
  const IkResult starts = SolveIk(checker, ts, home, rng, more);
  double far = goal->success ? (goal->q - start->q).cwiseAbs().maxCoeff() : 1e9;
  for (const Eigen::VectorXd& s : starts.solutions) {
    const IkResult g = SolveIk(checker, tg, s, rng, ik);
    if (!g.success) continue;
    const double f = (g.q - s).cwiseAbs().maxCoeff();
    if (!g.on_seed_branch && f >= far) continue;
    far = f;
    *goal = g;
    start->q = s;
    if (g.on_seed_branch) break;
  }
  return goal->success;
}

}  // namespace

std::vector<Instance> ResolveInstances(const Task& task, const CollisionWorld& world, uint64_t seed,
                                       const IkOptions& ik) {
  CollisionChecker checker(world);
  std::vector<Instance> out;
  for (size_t i = 0; i < task.instances.size(); ++i) {
    const InstanceSpec& s = task.instances[i];
    std::mt19937_64 rng(seed + 7919 * i);
    Instance inst;
    inst.name = s.name;
    inst.split = s.split;
    std::string where;
    const bool by_ik = !JointsFor(s.start, world.robot, task.robot, &where) &&
                       !JointsFor(s.goal, world.robot, task.robot, &where);
    IkResult rs, rg;
    if (by_ik &&
        SolveEndpoints(&checker, *s.start.ee, *s.goal.ee, world.robot.home, &rng, ik, &rs, &rg)) {
      inst.start = rs.q;
      inst.goal = rg.q;
    } else {
      rng.seed(seed + 7919 * i);  // as if tried alone: the messages name the failing end
      inst.start = ResolvePose(s.start, &checker, world.robot.home, &rng, ik, task.robot);
      inst.goal = ResolvePose(s.goal, &checker, inst.start, &rng, ik, task.robot);
    }
    out.push_back(inst);
  }
  return out;
}

std::vector<Instance> GenerateInstances(const Task& task, const CollisionWorld& world, int n,
                                        uint64_t seed, const IkOptions& ik_in,
                                        GenerateStats* stats) {
  GenerateStats local;
  GenerateStats& st = stats ? *stats : local;
  if (!task.generator.defined)
    throw InputError(task.file + ": generator: the task has no generator region");
  CollisionChecker checker(world);
  std::mt19937_64 rng(seed);
  IkOptions ik = ik_in;
  ik.max_attempts = std::min(ik.max_attempts, 20);
  std::vector<Instance> out;
  const GeneratorSpec& g = task.generator;
  auto draw = [&](const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    Eigen::Vector3d p;
    for (int k = 0; k < 3; ++k) p[k] = std::uniform_real_distribution<double>(lo[k], hi[k])(rng);
    return p;
  };
  int tries = 0;
  while (static_cast<int>(out.size()) < n) {
    if (++tries > 50 * n + 100)
      throw InputError(g.where + ": could not find " + std::to_string(n) +
                       " reachable, collision-free instances (found " + std::to_string(out.size()) +
                       "); enlarge or move the regions");
    EeTarget ts = g.orientation, tg = g.orientation;
    ts.position = draw(g.start_min, g.start_max);
    tg.position = draw(g.goal_min, g.goal_max);
    ++st.draws;
    if ((ts.position - tg.position).norm() < 0.15) {
      ++st.too_close;
      continue;
    }
    // IK restarts draw from a stream of this draw's own, so that a change in how IK searches
    // never moves the positions of the instances after it.
    std::mt19937_64 ik_rng(seed + 0x9E3779B97F4A7C15ull * st.draws);
    IkResult rs, rg;
    if (!SolveEndpoints(&checker, ts, tg, world.robot.home, &ik_rng, ik, &rs, &rg)) {
      ++st.unreachable;
      continue;
    }
    Instance inst;
    inst.name = task.name + "_gen_" + std::to_string(out.size());
    inst.split = "train";
    inst.start = rs.q;
    inst.goal = rg.q;
    out.push_back(inst);
  }
  return out;
}

void WriteTaskFile(const std::string& path, const Task& task, const std::vector<Instance>& inst,
                   const std::vector<std::string>& joint_names) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  const bool is_path = task.scene.size() > 4 && task.scene.substr(task.scene.size() - 4) == ".xml";
  e << YAML::Key << "scene" << YAML::Value
    << (is_path ? fs::absolute(task.scene_path).string() : task.scene);
  e << YAML::Key << "robot" << YAML::Value << task.robot;  // whose joints the lists are
  e << YAML::Key << "T" << YAML::Value << task.T;
  e << YAML::Key << "duration" << YAML::Value << task.duration;
  e << YAML::Key << "instances" << YAML::Value << YAML::BeginMap;
  for (const char* split : {"train", "held_out"}) {
    bool any = false;
    for (const auto& i : inst) any |= i.split == split;
    if (!any) continue;
    e << YAML::Key << split << YAML::Value << YAML::BeginSeq;
    for (const auto& i : inst) {
      if (i.split != split) continue;
      auto vec = [&](const Eigen::VectorXd& v) {
        e << YAML::Flow << YAML::BeginSeq;
        for (int k = 0; k < v.size(); ++k) e << v[k];
        e << YAML::EndSeq;
      };
      e << YAML::BeginMap << YAML::Key << "name" << YAML::Value << i.name;
      e << YAML::Key << "start" << YAML::Value << YAML::BeginMap << YAML::Key << "joints"
        << YAML::Value;
      vec(i.start);
      e << YAML::EndMap << YAML::Key << "goal" << YAML::Value << YAML::BeginMap << YAML::Key
        << "joints" << YAML::Value;
      vec(i.goal);
      e << YAML::EndMap << YAML::EndMap;
    }
    e << YAML::EndSeq;
  }
  e << YAML::EndMap << YAML::EndMap;
  WriteFileAtomic(
      path, "# Generated by stylecost from " + task.file + "; joints: " +
                [&] {
                  std::string s;
                  for (const auto& n : joint_names) s += (s.empty() ? "" : " ") + n;
                  return s;
                }() +
                " (radians)\n" + e.c_str() + "\n");
}

}  // namespace stylecost
