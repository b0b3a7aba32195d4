#include "tasks/robot_file.h"

#include <sys/stat.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <vector>

#include "core/error.h"
#include "core/file_util.h"
#include "core/fnv.h"
#include "tasks/task.h"
#include "tasks/yaml_util.h"

namespace fs = std::filesystem;

namespace stylecost {
namespace {

RobotFrame ReadFrame(const YamlReader& y, const YAML::Node& n, const std::string& key) {
  y.ExpectMap(n, key, {"site", "body", "pos", "quat"});
  RobotFrame f;
  if (y.Has(n, "site") == y.Has(n, "body"))
    y.Fail(n, key, "expected one of site (a site of the model) or body (with pos and quat)");
  if (y.Has(n, "site")) {
    if (y.Has(n, "pos") || y.Has(n, "quat"))
      y.Fail(n, key, "pos and quat go with body, not with site (a site has its own pose)");
    f.site = y.String(n["site"], key + ".site");
  } else {
    f.body = y.String(n["body"], key + ".body");
    if (y.Has(n, "pos")) f.pos = y.Vector(n["pos"], key + ".pos", 3);
    if (y.Has(n, "quat")) {
      const Eigen::VectorXd q = y.Vector(n["quat"], key + ".quat", 4);
      if (q.norm() < 1e-9) y.Fail(n["quat"], key + ".quat", "expected a non-zero quaternion");
      f.quat = q.normalized();
    }
  }
  return f;
}

}  // namespace

std::vector<std::string> ShippedRobots() {
  std::vector<std::string> out;
  const fs::path dir = DefaultAssetsDir() + "/robots";
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".yaml") out.push_back(e.path().stem().string());
  std::sort(out.begin(), out.end());
  return out;
}

std::string ResolveRobotPath(const std::string& ref, const std::string& relative_to) {
  if (ref.empty()) return ResolveRobotPath(kDefaultRobot);
  const bool path = ref.find('/') != std::string::npos ||
                    (ref.size() > 5 && ref.substr(ref.size() - 5) == ".yaml");
  if (path) {
    fs::path p(ref);
    if (p.is_relative() && !relative_to.empty()) p = fs::absolute(relative_to).parent_path() / p;
    return p.lexically_normal().string();
  }
  const std::string shipped = DefaultAssetsDir() + "/robots/" + ref + ".yaml";
  if (IsRegularFile(shipped)) return shipped;
  std::string names;
  for (const std::string& n : ShippedRobots()) names += (names.empty() ? "" : ", ") + n;
  throw InputError("robot '" + Excerpt(ref) + "' is not a shipped robot (" + names +
                   ") or a robot file (a path to a .yaml file)");
}

RobotSpec ReadRobotFile(const std::string& path) {
  if (!PathExists(path)) throw InputError(path + ": robot file not found");
  YamlReader y(path);
  const YAML::Node& root = y.root();
  y.ExpectMap(root, "",
              {"name", "model", "source", "end_effector", "base", "home", "ignore_collisions",
               "torque_limits", "mount", "meshdir"});
  RobotSpec r;
  r.file = path;
  r.name = y.Has(root, "name") ? y.String(root["name"], "name") : fs::path(path).stem().string();
  if (r.name.empty()) y.Fail(root["name"], "name", "expected a non-empty name");
  const YAML::Node model = y.Required(root, "", "model");
  fs::path m(y.String(model, "model"));
  if (m.is_relative()) m = fs::absolute(path).parent_path() / m;
  r.model = m.lexically_normal().string();
  if (!IsRegularFile(r.model))
    y.Fail(model, "model", "file not found: " + r.model + " (an MJCF .xml or a URDF .urdf)");
  const std::string ext = m.extension().string();
  if (ext != ".xml" && ext != ".urdf" && ext != ".mjcf")
    y.Fail(model, "model", "expected an MJCF (.xml) or URDF (.urdf) file, got '" + ext + "'");
  if (y.Has(root, "source")) y.String(root["source"], "source");
  if (y.Has(root, "meshdir")) {
    if (ext != ".urdf")
      y.Fail(root["meshdir"], "meshdir",
             "only for a URDF (an MJCF names its own <compiler meshdir=...>)");
    fs::path d(y.String(root["meshdir"], "meshdir"));
    if (d.is_relative()) d = fs::absolute(path).parent_path() / d;
    r.meshdir = d.lexically_normal().string();
    while (r.meshdir.size() > 1 && r.meshdir.back() == '/') r.meshdir.pop_back();
    if (!fs::is_directory(r.meshdir))
      y.Fail(root["meshdir"], "meshdir", "no such folder: " + r.meshdir);
  }
  if (y.Has(root, "end_effector")) r.ee = ReadFrame(y, root["end_effector"], "end_effector");
  if (y.Has(root, "base")) r.base = ReadFrame(y, root["base"], "base");
  if (y.Has(root, "home")) r.home = y.Vector(root["home"], "home");
  if (y.Has(root, "mount")) {
    const YAML::Node n = root["mount"];
    y.ExpectMap(n, "mount", {"pos", "quat"});
    if (y.Has(n, "pos")) r.mount_pos = y.Vector(n["pos"], "mount.pos", 3);
    if (y.Has(n, "quat")) {
      const Eigen::VectorXd q = y.Vector(n["quat"], "mount.quat", 4);
      if (q.norm() < 1e-9) y.Fail(n["quat"], "mount.quat", "expected a non-zero quaternion");
      r.mount_quat = q.normalized();
    }
  }
  if (y.Has(root, "torque_limits")) {
    r.torque_limits = y.Vector(root["torque_limits"], "torque_limits");
    if ((r.torque_limits.array() <= 0).any())
      y.Fail(root["torque_limits"], "torque_limits", "expected positive torques (N m)");
  }
  if (y.Has(root, "ignore_collisions")) {
    const YAML::Node ig = root["ignore_collisions"];
    if (!ig.IsSequence())
      y.Fail(ig, "ignore_collisions", "expected a list of body pairs ([[a, b], ...])");
    for (size_t i = 0; i < ig.size(); ++i) {
      const std::string k = "ignore_collisions[" + std::to_string(i) + "]";
      if (!ig[i].IsSequence() || ig[i].size() != 2)
        y.Fail(ig[i], k, "expected a pair of body names [a, b]");
      r.ignore.emplace_back(y.String(ig[i][0], k), y.String(ig[i][1], k));
    }
  }
  return r;
}

std::shared_ptr<const MujocoModel> LoadScene(const std::string& scene_path,
                                             const std::string& robot) {
  if (IsRegularFile(scene_path) && !SceneTakesRobot(scene_path)) {
    if (!robot.empty() && fs::path(ResolveRobotPath(robot)).stem() != kDefaultRobot &&
        robot != kDefaultRobot)
      throw InputError(scene_path +
                       ": the scene holds its own arm (it has no robot_mount body); "
                       "robot '" +
                       Excerpt(robot) + "' cannot be placed in it");
    return MujocoModel::Load(scene_path);
  }
  return MujocoModel::Load(scene_path, ReadRobotFile(ResolveRobotPath(robot)));
}

std::string RobotReference(const RobotSpec& robot, const std::string& file_path) {
  if (robot.file.empty()) return "";
  const fs::path f = fs::absolute(robot.file).lexically_normal();
  const fs::path shipped = fs::absolute(DefaultAssetsDir() + "/robots").lexically_normal();
  if (f.parent_path() == shipped) return f.stem().string();
  if (file_path == "/") return f.string();
  return f.lexically_relative(fs::absolute(file_path).parent_path()).string();
}

namespace {

// The hash; *assets gets the asset files read, *includes whether the model includes others.
std::string ComputeRobotHash(const RobotSpec& robot, std::vector<std::string>* assets,
                             bool* includes) {
  uint64_t h = kFnvOffset;
  const std::string file_bytes = robot.file.empty() ? "" : ReadFile(robot.file);
  const std::string model_bytes = robot.model.empty() ? "" : ReadFile(robot.model);
  h = Fnv1a(h, file_bytes.data(), file_bytes.size());
  h = Fnv1a(h, model_bytes.data(), model_bytes.size());
  // What the model reads besides itself: its included files (through the expanded text) and
  // its mesh and texture files, so that an edited collision mesh changes the robot's hash.
  // A model with neither hashes as its two files alone.
  if (!robot.model.empty()) {
    const RobotModelText t = RobotModelXml(robot);
    *includes = model_bytes.find("<include") != std::string::npos;
    if (*includes) {
      // The expanded text, its folder left out of the absolute asset paths.
      std::string x = t.xml;
      const std::string dir = fs::path(robot.model).parent_path().string() + "/";
      for (size_t at = x.find(dir); at != std::string::npos; at = x.find(dir, at))
        x.erase(at, dir.size());
      h = Fnv1a(h, x.data(), x.size());
    }
    for (const std::string& f : t.asset_files) {
      const std::string name = fs::path(f).filename().string(), bytes = ReadFile(f);
      h = Fnv1a(h, name.data(), name.size());  // not the folder: the same on every machine
      h = Fnv1a(h, bytes.data(), bytes.size());
      assets->push_back(f);
    }
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

// A file's size and modification time (ns): a memoized hash is reused only while every file
// it read still has the same.
std::string Stamp(const std::string& path) {
  struct stat st;
  if (stat(path.c_str(), &st) != 0) return "-";
  return std::to_string(st.st_size) + ":" + std::to_string(st.st_mtim.tv_sec) + "." +
         std::to_string(st.st_mtim.tv_nsec);
}

}  // namespace

std::string RobotHash(const RobotSpec& robot) {
  // Memoized per robot: the hash loads the model in MuJoCo (~2 ms, an mjModel allocated and
  // freed), and a sweep fingerprints every point; 2,000 points paid 4 s and the allocator's
  // growth for it. Keyed by the paths, checked by the stamps of every file read.
  struct Entry {
    std::vector<std::pair<std::string, std::string>> stamps;  // (path, Stamp)
    std::string hash;
  };
  static std::mutex mu;
  static std::map<std::string, Entry> memo;
  const std::string key = robot.file + "\n" + robot.model + "\n" + robot.meshdir;
  {
    std::lock_guard<std::mutex> lock(mu);
    auto it = memo.find(key);
    if (it != memo.end()) {
      bool same = true;
      for (const auto& [path, stamp] : it->second.stamps) same = same && Stamp(path) == stamp;
      if (same) return it->second.hash;
      memo.erase(it);
    }
  }
  std::vector<std::string> read;
  for (const std::string& f : {robot.file, robot.model})
    if (!f.empty()) read.push_back(f);
  Entry e;
  // Stamps before reading: a file edited while it is hashed fails the next check.
  std::vector<std::string> before;
  for (const std::string& f : read) before.push_back(Stamp(f));
  std::vector<std::string> assets;
  bool includes = false;
  e.hash = ComputeRobotHash(robot, &assets, &includes);
  if (includes) return e.hash;  // the included files are not listed: not memoized
  for (size_t i = 0; i < read.size(); ++i) e.stamps.push_back({read[i], before[i]});
  for (const std::string& f : assets) e.stamps.push_back({f, Stamp(f)});
  std::lock_guard<std::mutex> lock(mu);
  memo[key] = e;
  return e.hash;
}

}  // namespace stylecost
