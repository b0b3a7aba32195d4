#include "core/world_io.h"

#include <cmath>

#include "core/error.h"
#include "core/file_util.h"

namespace stylecost {
namespace {

using nlohmann::json;

const char* kTypes[] = {"sphere", "capsule", "cylinder", "box", "convex"};
constexpr int kNumTypes = 5;

json Pose(const Eigen::Isometry3d& p) {
  json j = json::array();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) j.push_back(p.matrix()(r, c));
  return j;
}

json Vec(const Eigen::VectorXd& v) {
  json j = json::array();
  for (int i = 0; i < v.size(); ++i)
    j.push_back(std::isfinite(v[i]) ? json(v[i]) : json(v[i] > 0 ? "inf" : "-inf"));
  return j;
}

json ShapeJson(const Shape& s) {
  json j = {
      {"name", s.name},      {"body_name", s.body_name}, {"type", kTypes[static_cast<int>(s.type)]},
      {"size", Vec(s.size)}, {"body", s.body},           {"pose", Pose(s.pose)}};
  if (s.type == Shape::Type::kConvex) {  // flat [x y z ...] and [i j k ...]
    json v = json::array(), f = json::array();
    for (const Eigen::Vector3d& p : s.hull->vertices)
      for (int i = 0; i < 3; ++i) v.push_back(p[i]);
    for (const auto& t : s.hull->faces)
      for (int i : t) f.push_back(i);
    j["vertices"] = v;
    j["faces"] = f;
  }
  return j;
}

// Reads fields of one object, naming them in errors ("what: field: expected ...").
class Fields {
 public:
  Fields(const json& j, std::string where) : j_(j), where_(std::move(where)) {
    if (!j_.is_object()) Fail("", "expected an object");
  }
  [[noreturn]] void Fail(const std::string& k, const std::string& msg) const {
    throw InputError(where_ + (k.empty() ? "" : "." + k) + ": " + msg);
  }
  const json& At(const std::string& k) const {
    if (!j_.contains(k)) Fail(k, "missing");
    return j_.at(k);
  }
  std::string Str(const std::string& k) const {
    if (!At(k).is_string()) Fail(k, "expected a string");
    return At(k).get<std::string>();
  }
  int Int(const std::string& k) const {
    if (!At(k).is_number_integer()) Fail(k, "expected an integer");
    return At(k).get<int>();
  }
  Eigen::VectorXd Vector(const std::string& k, int n = -1) const {
    const json& a = At(k);
    if (!a.is_array() || (n >= 0 && static_cast<int>(a.size()) != n))
      Fail(k, n >= 0 ? "expected " + std::to_string(n) + " numbers" : "expected numbers");
    Eigen::VectorXd v(a.size());
    for (size_t i = 0; i < a.size(); ++i) {
      if (a[i].is_number())
        v[i] = a[i].get<double>();
      else if (a[i] == "inf" || a[i] == "-inf")
        v[i] = a[i] == "inf" ? INFINITY : -INFINITY;
      else
        Fail(k, "expected numbers");
    }
    return v;
  }
  Eigen::Isometry3d Pose(const std::string& k) const {
    const Eigen::VectorXd v = Vector(k, 12);
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) p.matrix()(r, c) = v[4 * r + c];
    return p;
  }

 private:
  const json& j_;
  std::string where_;
};

Shape ReadShape(const json& j, const std::string& where, int num_bodies) {
  const Fields f(j, where);
  Shape s;
  s.name = f.Str("name");
  s.body_name = f.Str("body_name");
  const std::string type = f.Str("type");
  int t = 0;
  while (t < kNumTypes && type != kTypes[t]) ++t;
  if (t == kNumTypes)
    f.Fail("type", "expected sphere, capsule, cylinder, box or convex, got '" + type + "'");
  s.type = static_cast<Shape::Type>(t);
  s.size = f.Vector("size", 3);
  if (s.type == Shape::Type::kConvex) {
    const Eigen::VectorXd v = f.Vector("vertices");
    if (v.size() % 3 != 0) f.Fail("vertices", "expected x y z triples");
    const json& fj = f.At("faces");
    if (!fj.is_array() || fj.size() % 3 != 0) f.Fail("faces", "expected vertex index triples");
    auto hull = std::make_shared<ConvexHull>();
    for (int i = 0; i < v.size(); i += 3) hull->vertices.emplace_back(v[i], v[i + 1], v[i + 2]);
    for (size_t i = 0; i < fj.size(); i += 3) {
      for (size_t k = 0; k < 3; ++k)
        if (!fj[i + k].is_number_integer()) f.Fail("faces", "expected integers");
      hull->faces.push_back({fj[i].get<int>(), fj[i + 1].get<int>(), fj[i + 2].get<int>()});
    }
    hull->Finish(where + ".faces");
    s.hull = hull;
  }
  s.body = f.Int("body");
  if (s.body < -1 || s.body >= num_bodies) f.Fail("body", "no such body");
  s.pose = f.Pose("pose");
  return s;
}

}  // namespace

const char* ShapeTypeName(Shape::Type t) { return kTypes[static_cast<int>(t)]; }

json ToJson(const CollisionWorld& w) {
  const RobotModel& r = w.robot;
  json bodies = json::array(), shapes = json::array(), obstacles = json::array();
  for (const Body& b : r.bodies)
    bodies.push_back({{"name", b.name},
                      {"parent", b.parent},
                      {"pose_in_parent", Pose(b.pose_in_parent)},
                      {"joint", b.joint},
                      {"axis", Vec(b.axis)},
                      {"anchor", Vec(b.anchor)}});
  for (const Shape& s : r.shapes) shapes.push_back(ShapeJson(s));
  for (const Shape& s : w.obstacles) obstacles.push_back(ShapeJson(s));
  return {{"format", "stylecost.world"},
          {"version", 1},
          {"robot",
           {{"bodies", bodies},
            {"joint_names", r.joint_names},
            {"lower", Vec(r.lower)},
            {"upper", Vec(r.upper)},
            {"shapes", shapes},
            {"ee_body", r.ee_body},
            {"ee_in_body", Pose(r.ee_in_body)},
            {"base_position", Vec(r.base_position)},
            {"home", Vec(r.home)}}},
          {"obstacles", obstacles},
          {"pairs", w.pairs}};
}

CollisionWorld WorldFromJson(const json& j, const std::string& what) {
  const Fields top(j, what);
  if (!j.contains("format") || j["format"] != "stylecost.world" || !j.contains("version") ||
      j["version"] != 1)
    top.Fail("format", "expected a stylecost.world file, version 1");
  CollisionWorld w;
  RobotModel& r = w.robot;
  const Fields rf(top.At("robot"), what + ".robot");
  const json& bodies = rf.At("bodies");
  if (!bodies.is_array()) rf.Fail("bodies", "expected an array");
  for (size_t i = 0; i < bodies.size(); ++i) {
    const Fields f(bodies[i], what + ".robot.bodies[" + std::to_string(i) + "]");
    Body b;
    b.name = f.Str("name");
    b.parent = f.Int("parent");
    if (b.parent < -1 || b.parent >= static_cast<int>(i))
      f.Fail("parent", "expected an earlier body");
    b.pose_in_parent = f.Pose("pose_in_parent");
    b.joint = f.Int("joint");
    b.axis = f.Vector("axis", 3);
    b.anchor = f.Vector("anchor", 3);
    r.bodies.push_back(b);
  }
  const json& names = rf.At("joint_names");
  if (!names.is_array()) rf.Fail("joint_names", "expected an array of names");
  for (const auto& n : names) r.joint_names.push_back(n.get<std::string>());
  const int D = r.dof();
  r.lower = rf.Vector("lower", D);
  r.upper = rf.Vector("upper", D);
  for (const Body& b : r.bodies)
    if (b.joint < -1 || b.joint >= D) rf.Fail("bodies", "a joint index is out of range");
  const int nb = static_cast<int>(r.bodies.size());
  const json& shapes = rf.At("shapes");
  for (size_t i = 0; i < shapes.size(); ++i)
    r.shapes.push_back(ReadShape(shapes[i], what + ".robot.shapes[" + std::to_string(i) + "]", nb));
  r.ee_body = rf.Int("ee_body");
  if (r.ee_body < 0 || r.ee_body >= nb) rf.Fail("ee_body", "no such body");
  r.ee_in_body = rf.Pose("ee_in_body");
  r.base_position = rf.Vector("base_position", 3);
  r.home = rf.Vector("home", D);
  const json& obstacles = top.At("obstacles");
  for (size_t i = 0; i < obstacles.size(); ++i)
    w.obstacles.push_back(
        ReadShape(obstacles[i], what + ".obstacles[" + std::to_string(i) + "]", 0));
  const json& pairs = top.At("pairs");
  for (const auto& p : pairs) {
    if (!p.is_array() || p.size() != 2) top.Fail("pairs", "expected [a, b] shape index pairs");
    const int a = p[0].get<int>(), b = p[1].get<int>();
    if (a < 0 || a >= static_cast<int>(r.shapes.size()) || b < 0 || b >= w.num_shapes())
      top.Fail("pairs", "a shape index is out of range");
    w.pairs.push_back({a, b});
  }
  return w;
}

void WriteWorldFile(const std::string& path, const CollisionWorld& w) {
  WriteFileAtomic(path, ToJson(w).dump(1) + "\n");
}

CollisionWorld ReadWorldFile(const std::string& path) {
  return WorldFromJson(ReadJsonFile(path, "a world file"), path);
}

}  // namespace stylecost
