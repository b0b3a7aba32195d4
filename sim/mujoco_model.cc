#include "sim/mujoco_model.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <sstream>

#include "core/error.h"
#include "core/file_util.h"
#include "core/interpolation.h"
#include "sim/mesh_hull.h"
#include "sim/mj_data.h"

namespace stylecost {
namespace {

thread_local std::vector<std::string> t_warnings;

struct MujocoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void OnError(const char* msg) { throw MujocoError(std::string("MuJoCo error: ") + msg); }
void OnWarning(const char* msg) { t_warnings.emplace_back(msg); }

Eigen::Isometry3d Pose(const double* pos, const double* quat) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(pos[0], pos[1], pos[2]);
  X.linear() =
      Eigen::Quaterniond(quat[0], quat[1], quat[2], quat[3]).normalized().toRotationMatrix();
  return X;
}

Eigen::Isometry3d PoseXmat(const double* pos, const double* mat) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(pos[0], pos[1], pos[2]);
  X.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(mat);
  return X;
}

// World axis-aligned box of geom g (after kinematics), half extents and center. False for
// unbounded geoms (planes, height fields).
bool GeomAabb(const mjModel* m, const mjData* d, int g, double c[3], double e[3]) {
  const double* R = d->geom_xmat + 9 * g;  // row-major, columns are the geom axes
  const double* sz = m->geom_size + 3 * g;
  for (int i = 0; i < 3; ++i) c[i] = d->geom_xpos[3 * g + i];
  switch (m->geom_type[g]) {
    case mjGEOM_SPHERE:
      e[0] = e[1] = e[2] = sz[0];
      return true;
    case mjGEOM_CAPSULE:
      for (int i = 0; i < 3; ++i) e[i] = std::abs(R[3 * i + 2]) * sz[1] + sz[0];
      return true;
    case mjGEOM_CYLINDER:
      for (int i = 0; i < 3; ++i) {
        const double z = R[3 * i + 2];
        e[i] = std::abs(z) * sz[1] + sz[0] * std::sqrt(std::max(0.0, 1 - z * z));
      }
      return true;
    case mjGEOM_BOX:
      for (int i = 0; i < 3; ++i)
        e[i] = std::abs(R[3 * i]) * sz[0] + std::abs(R[3 * i + 1]) * sz[1] +
               std::abs(R[3 * i + 2]) * sz[2];
      return true;
    case mjGEOM_PLANE:
    case mjGEOM_HFIELD:
      return false;
    default:
      e[0] = e[1] = e[2] = m->geom_rbound[g];
      return m->geom_rbound[g] > 0;
  }
}

// Contact filter: MuJoCo's own rules (contype/conaffinity, parent-child welds; <exclude> is
// applied before this callback), plus a conservative box test that skips the narrow phase
// for pairs whose world boxes, grown by the contact margin, are apart. The contacts found are
// the same as without it (a test compares them); MuJoCo 2.2.2 otherwise runs capsule-box
// narrow phase for every link against the large table box at every step.
int ContactFilter(const mjModel* m, mjData* d, int g1, int g2) {
  if (!((m->geom_contype[g1] & m->geom_conaffinity[g2]) ||
        (m->geom_contype[g2] & m->geom_conaffinity[g1])))
    return 1;
  const int w1 = m->body_weldid[m->geom_bodyid[g1]], w2 = m->body_weldid[m->geom_bodyid[g2]];
  if (w1 == w2) return 1;  // one body, or bodies welded together (a payload on the hand)
  if (!(m->opt.disableflags & mjDSBL_FILTERPARENT) && w1 && w2) {
    const int p1 = m->body_weldid[m->body_parentid[w1]];
    const int p2 = m->body_weldid[m->body_parentid[w2]];
    if (w1 == p2 || w2 == p1) return 1;
  }
  const double margin = std::max(m->geom_margin[g1], m->geom_margin[g2]);
  // Bounding spheres first (cheap; MuJoCo's own next test), then the boxes.
  const double r = m->geom_rbound[g1] + m->geom_rbound[g2] + margin;
  if (m->geom_rbound[g1] > 0 && m->geom_rbound[g2] > 0) {
    const double* p1 = d->geom_xpos + 3 * g1;
    const double* p2 = d->geom_xpos + 3 * g2;
    const double dx = p1[0] - p2[0], dy = p1[1] - p2[1], dz = p1[2] - p2[2];
    if (dx * dx + dy * dy + dz * dz > r * r) return 1;
  }
  double c1[3], e1[3], c2[3], e2[3];
  if (!GeomAabb(m, d, g1, c1, e1) || !GeomAabb(m, d, g2, c2, e2)) return 0;
  for (int i = 0; i < 3; ++i)
    if (std::abs(c1[i] - c2[i]) > e1[i] + e2[i] + margin) return 1;
  return 0;
}

}  // namespace

void InstallMujocoHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = OnError;
    mju_user_warning = OnWarning;
    mjcb_contactfilter = ContactFilter;
  });
}

std::vector<std::string> TakeMujocoWarnings() {
  std::vector<std::string> w;
  w.swap(t_warnings);
  return w;
}

std::shared_ptr<const MujocoModel> MujocoModel::Load(const std::string& path) {
  InstallMujocoHandlers();
  if (!PathExists(path)) throw InputError(path + ": model file not found");
  if (!IsRegularFile(path)) throw InputError(path + ": expected a regular file (an MJCF model)");
  char err[1024] = "";
  mjModel* m = nullptr;
  try {
    m = mj_loadXML(path.c_str(), nullptr, err, sizeof err);
  } catch (const MujocoError& e) {
    throw InputError(path + ": " + e.what());
  }
  if (!m) throw InputError(path + ": MuJoCo could not load the model: " + err);
  std::shared_ptr<MujocoModel> out(new MujocoModel);
  out->m_ = m;
  out->path_ = path;
  out->Build();
  return out;
}

std::shared_ptr<const MujocoModel> MujocoModel::Load(const std::string& scene_path,
                                                     const RobotSpec& robot) {
  InstallMujocoHandlers();
  if (!PathExists(scene_path)) throw InputError(scene_path + ": scene file not found");
  const std::string xml = ComposeScene(scene_path, robot);
  // MuJoCo 2.2.2 loads only files: the composed text goes into a virtual file system (every
  // path in it is absolute). mjVFS is ~2 MB: on the heap.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const std::string vname = "stylecost_composed.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), vname.c_str(), static_cast<int>(xml.size())) != 0)
    throw std::runtime_error("MuJoCo's virtual file system refused the composed model");
  std::memcpy(vfs->filedata[vfs->nfile - 1], xml.data(), xml.size());
  char err[1024] = "";
  mjModel* m = nullptr;
  const std::string what = "robot " + robot.name + " (" + robot.file + ") in scene " + scene_path;
  try {
    m = mj_loadXML(vname.c_str(), vfs.get(), err, sizeof err);
  } catch (const MujocoError& e) {
    mj_deleteVFS(vfs.get());
    throw InputError(what + ": " + e.what());
  }
  mj_deleteVFS(vfs.get());
  if (!m) throw InputError(what + ": MuJoCo could not load the composed model: " + err);
  std::shared_ptr<MujocoModel> out(new MujocoModel);
  out->m_ = m;
  out->path_ = scene_path;
  out->robot_ = robot;
  out->Build();
  return out;
}

std::vector<std::string> MujocoModel::JointsWithoutMotor() const {
  std::vector<bool> driven(m_->njnt, false);
  for (int a = 0; a < m_->nu; ++a)
    if (m_->actuator_trntype[a] == mjTRN_JOINT) driven[m_->actuator_trnid[2 * a]] = true;
  std::vector<std::string> out;
  for (int j = 0; j < m_->njnt; ++j)
    if (!driven[j]) out.push_back(MjName(m_, mjOBJ_JOINT, j));
  return out;
}

MujocoModel::~MujocoModel() {
  if (m_) mj_deleteModel(m_);
}

std::string MjName(const mjModel* m, int type, int id) {
  const char* n = mj_id2name(m, type, id);
  if (n && *n) return n;
  if (type == mjOBJ_BODY && id == 0) return "world";
  const char* kind = mju_type2Str(type);
  return std::string(kind ? kind : "object") + "#" + std::to_string(id);
}

namespace {

// "FILE:LINE" of the MJCF element named `name` (name="..."), searched in `path` and the files
// it includes (<include file="..."/>, relative to the including file), for messages about a
// compiled model's element. Empty when not found (a generated name such as geom#3).
std::string ElementLine(const std::string& path, const std::string& name, int depth = 0) {
  if (depth > 8 || name.empty() || name.find('#') != std::string::npos) return "";
  std::string text;
  try {
    text = ReadFile(path);
  } catch (const InputError&) {
    return "";
  }
  const std::string needle = "name=\"" + name + "\"";
  for (size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) {
    if (at > 0 && text[at - 1] != ' ' && text[at - 1] != '\t' && text[at - 1] != '\n') continue;
    return path + ":" + std::to_string(1 + std::count(text.begin(), text.begin() + at, '\n'));
  }
  const std::string inc = "<include file=\"";
  for (size_t at = text.find(inc); at != std::string::npos; at = text.find(inc, at + 1)) {
    const size_t from = at + inc.size(), to = text.find('"', from);
    if (to == std::string::npos) break;
    const std::filesystem::path f =
        std::filesystem::path(path).parent_path() / text.substr(from, to - from);
    const std::string found = ElementLine(f.string(), name, depth + 1);
    if (!found.empty()) return found;
  }
  return "";
}

}  // namespace

void MujocoModel::Build() {
  const mjModel* m = m_;
  name_ = m->names;  // the model name comes first in the names buffer
  auto bad = [&](const std::string& what) { throw InputError(path_ + ": " + what); };
  // The same, at the named element's line when the files show it ("FILE:LINE: geom x: ...").
  auto bad_at = [&](const std::string& element, const std::string& name, const std::string& what) {
    std::string where = robot_.model.empty() ? "" : ElementLine(robot_.model, name);
    if (where.empty()) where = ElementLine(path_, name);
    throw InputError((where.empty() ? path_ : where) + ": " + element + " " + name + ": " + what);
  };
  MjDataPtr d(mj_makeData(m));
  for (int i = 0; i < m->nq; ++i) d->qpos[i] = 0;
  mj_kinematics(m, d.get());

  RobotModel& r = world_.robot;
  if (m->njnt == 0) bad("the model has no joints; expected an arm of hinge joints");
  std::vector<int> body_index(m->nbody, -1);
  for (int j = 0; j < m->njnt; ++j) {
    const char* jn = mj_id2name(m, mjOBJ_JOINT, j);
    const std::string jname = jn && *jn ? jn : ("joint" + std::to_string(j));
    if (m->jnt_type[j] != mjJNT_HINGE) bad_at("joint", jname, "only hinge joints are supported");
    if (m->jnt_qposadr[j] != j || m->qpos0[j] != 0.0)
      bad_at("joint", jname, "expected qpos0 = 0 and one joint per body");
    r.joint_names.push_back(jname);
  }
  const int D = m->njnt;
  r.lower.resize(D);
  r.upper.resize(D);
  for (int j = 0; j < D; ++j) {
    r.lower[j] = m->jnt_limited[j] ? m->jnt_range[2 * j] : -INFINITY;
    r.upper[j] = m->jnt_limited[j] ? m->jnt_range[2 * j + 1] : INFINITY;
  }
  // A body welded to a moving parent (a payload on the hand, a tool flange) is folded into that
  // parent: its shapes and sites move with it, and forward kinematics has one body less.
  // in_body[b]: body b's frame in the frame of RobotModel body body_index[b].
  std::vector<Eigen::Isometry3d> in_body(m->nbody, Eigen::Isometry3d::Identity());
  for (int b = 1; b < m->nbody; ++b) {
    if (m->body_weldid[b] == 0) continue;  // static
    if (m->body_jntnum[b] > 1)
      bad_at("body", MjName(m, mjOBJ_BODY, b), "more than one joint per body is not supported");
    const int p = m->body_parentid[b];
    const Eigen::Isometry3d local = Pose(m->body_pos + 3 * b, m->body_quat + 4 * b);
    if (m->body_jntnum[b] == 0 && m->body_weldid[p] != 0) {
      body_index[b] = body_index[p];
      in_body[b] = in_body[p] * local;
      continue;
    }
    Body body;
    body.name = MjName(m, mjOBJ_BODY, b);
    body.pose_in_parent = local;
    if (m->body_weldid[p] != 0) {
      body.parent = body_index[p];
      body.pose_in_parent = in_body[p] * local;
    } else {
      body.pose_in_parent = PoseXmat(d->xpos + 3 * p, d->xmat + 9 * p) * body.pose_in_parent;
    }
    if (m->body_jntnum[b] == 1) {
      const int j = m->body_jntadr[b];
      body.joint = j;
      body.axis =
          Eigen::Vector3d(m->jnt_axis[3 * j], m->jnt_axis[3 * j + 1], m->jnt_axis[3 * j + 2])
              .normalized();
      body.anchor =
          Eigen::Vector3d(m->jnt_pos[3 * j], m->jnt_pos[3 * j + 1], m->jnt_pos[3 * j + 2]);
    }
    body_index[b] = static_cast<int>(r.bodies.size());
    r.bodies.push_back(body);
  }
  const int ee = mj_name2id(m, mjOBJ_SITE, "ee");
  if (ee < 0) bad("no site named 'ee' (the end effector; its z axis is where the hand points)");
  r.ee_body = body_index[m->site_bodyid[ee]];
  if (r.ee_body < 0) bad("site 'ee' must be on a moving body of the arm");
  r.ee_in_body = in_body[m->site_bodyid[ee]] * Pose(m->site_pos + 3 * ee, m->site_quat + 4 * ee);
  const int base = mj_name2id(m, mjOBJ_SITE, "base");
  if (base >= 0) {
    r.base_position = Eigen::Vector3d(d->site_xpos[3 * base], d->site_xpos[3 * base + 1],
                                      d->site_xpos[3 * base + 2]);
  } else {
    r.base_position = r.bodies[0].pose_in_parent.translation();
  }
  const int home = mj_name2id(m, mjOBJ_KEY, "home");
  r.home = home >= 0
               ? Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(m->key_qpos + home * m->nq, D))
               : Eigen::VectorXd::Zero(D);
  if (robot_.home.size() > 0) {
    if (robot_.home.size() != D)
      throw InputError(robot_.file + ": home: expected " + std::to_string(D) +
                       " joint angles (the model's joints), got " +
                       std::to_string(robot_.home.size()));
    r.home = robot_.home;
  }
  r.home = r.home.cwiseMax(r.lower).cwiseMin(r.upper);
  r.name = robot_.name;  // empty: the scene holds its own arm

  // Collision shapes: every geom that takes part in contacts.
  std::vector<int> shape_geom;  // shape index -> geom id (arm shapes first, then obstacles)
  std::vector<int> obstacle_geom;
  for (int pass = 0; pass < 2; ++pass)
    for (int g = 0; g < m->ngeom; ++g) {
      if (m->geom_contype[g] == 0 && m->geom_conaffinity[g] == 0) continue;
      const int b = m->geom_bodyid[g];
      const bool arm = m->body_weldid[b] != 0;
      if (arm != (pass == 0)) continue;
      Shape s;
      s.name = MjName(m, mjOBJ_GEOM, g);
      s.body_name = MjName(m, mjOBJ_BODY, b);
      switch (m->geom_type[g]) {
        case mjGEOM_SPHERE:
          s.type = Shape::Type::kSphere;
          break;
        case mjGEOM_CAPSULE:
          s.type = Shape::Type::kCapsule;
          break;
        case mjGEOM_CYLINDER:
          s.type = Shape::Type::kCylinder;
          break;
        case mjGEOM_BOX:
          s.type = Shape::Type::kBox;
          break;
        case mjGEOM_MESH:
          s.type = Shape::Type::kConvex;
          break;
        default:
          bad_at("geom", s.name,
                 "collision shape type " + std::to_string(m->geom_type[g]) +
                     " is not supported (use sphere, capsule, cylinder, box or mesh, or set "
                     "contype and conaffinity to 0)");
      }
      s.size =
          Eigen::Vector3d(m->geom_size[3 * g], m->geom_size[3 * g + 1], m->geom_size[3 * g + 2]);
      if (s.type == Shape::Type::kConvex) {
        std::string why;
        s.hull = MeshHull(m, m->geom_dataid[g], &why);
        if (!s.hull) bad_at("geom", s.name, why);
        s.size.setZero();
        for (const Eigen::Vector3d& v : s.hull->vertices) s.size = s.size.cwiseMax(v.cwiseAbs());
      }
      if (arm && s.type != Shape::Type::kCapsule && s.type != Shape::Type::kSphere &&
          s.type != Shape::Type::kConvex)
        bad_at("geom", s.name,
               "collision shapes on the arm must be capsules, spheres or meshes (exact "
               "signed distance); enclose it in one and set contype=\"0\" conaffinity=\"0\" on the "
               "visual geom");
      if (arm) {
        s.body = body_index[b];
        s.pose = in_body[b] * Pose(m->geom_pos + 3 * g, m->geom_quat + 4 * g);
        r.shapes.push_back(s);
      } else {
        s.body = -1;
        s.pose = PoseXmat(d->geom_xpos + 3 * g, d->geom_xmat + 9 * g);
        world_.obstacles.push_back(s);
      }
      shape_geom.push_back(g);
    }
  // MuJoCo's contact filters, so that FCL and MuJoCo check the same pairs.
  auto excluded = [&](int b1, int b2) {
    for (int e = 0; e < m->nexclude; ++e) {
      const int sig = m->exclude_signature[e];
      if (sig == ((b1 + 1) << 16) + b2 + 1 || sig == ((b2 + 1) << 16) + b1 + 1) return true;
    }
    return false;
  };
  const int na = static_cast<int>(r.shapes.size());
  for (int a = 0; a < na; ++a)
    for (int c = a + 1; c < static_cast<int>(shape_geom.size()); ++c) {
      const int g1 = shape_geom[a], g2 = shape_geom[c];
      const int b1 = m->geom_bodyid[g1], b2 = m->geom_bodyid[g2];
      const int w1 = m->body_weldid[b1], w2 = m->body_weldid[b2];
      if (w1 == w2) continue;
      const int pw1 = m->body_weldid[m->body_parentid[w1]];
      const int pw2 = m->body_weldid[m->body_parentid[w2]];
      if (w1 && w2 && (w1 == pw2 || w2 == pw1)) continue;  // parent-child filter
      if (!((m->geom_contype[g1] & m->geom_conaffinity[g2]) ||
            (m->geom_contype[g2] & m->geom_conaffinity[g1])))
        continue;
      if (excluded(b1, b2)) continue;
      world_.pairs.push_back({a, c});
    }
}

std::vector<MujocoContact> MujocoContactList(const MujocoModel& model, const Eigen::VectorXd& q) {
  const mjModel* m = model.model();
  MjDataPtr d(mj_makeData(m));
  for (int i = 0; i < m->nq; ++i) d->qpos[i] = q[i];
  mj_fwdPosition(m, d.get());
  std::vector<MujocoContact> out;
  for (int c = 0; c < d->ncon; ++c)
    out.push_back({MjName(m, mjOBJ_GEOM, d->contact[c].geom1),
                   MjName(m, mjOBJ_GEOM, d->contact[c].geom2), d->contact[c].dist});
  return out;
}

std::vector<std::string> MujocoContacts(const MujocoModel& model, const Eigen::VectorXd& q) {
  const mjModel* m = model.model();
  MjDataPtr d(mj_makeData(m));
  for (int i = 0; i < m->nq; ++i) d->qpos[i] = q[i];
  mj_fwdPosition(m, d.get());
  std::vector<std::string> out;
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    if (con.dist >= 0) continue;
    std::ostringstream os;
    os << MjName(m, mjOBJ_GEOM, con.geom1) << " / " << MjName(m, mjOBJ_GEOM, con.geom2) << " ("
       << con.dist << " m)";
    out.push_back(os.str());
  }
  return out;
}

MujocoPathCheck CheckPathWithMujoco(const MujocoModel& model, const Eigen::MatrixXd& x,
                                    int per_segment) {
  const mjModel* m = model.model();
  MjDataPtr d(mj_makeData(m));
  MujocoPathCheck out;
  const int T = static_cast<int>(x.cols());
  for (int i = 0; i <= (T - 1) * per_segment; ++i) {
    const double tau = i / static_cast<double>(per_segment);
    const Eigen::VectorXd q = PathPoint(x, tau);
    for (int j = 0; j < m->nq; ++j) d->qpos[j] = q[j];
    mj_fwdPosition(m, d.get());
    bool hit = false;
    for (int c = 0; c < d->ncon; ++c) {
      const mjContact& con = d->contact[c];
      if (con.dist >= 0) continue;
      hit = true;
      if (out.first_contact.empty()) {
        std::ostringstream os;
        os << MjName(m, mjOBJ_GEOM, con.geom1) << " / " << MjName(m, mjOBJ_GEOM, con.geom2)
           << " at phase " << tau;
        out.first_contact = os.str();
      }
      out.min_distance = std::min(out.min_distance, static_cast<double>(con.dist));
    }
    out.colliding_points += hit;
  }
  return out;
}

Eigen::Isometry3d MujocoEePose(const MujocoModel& model, const Eigen::VectorXd& q) {
  const mjModel* m = model.model();
  MjDataPtr d(mj_makeData(m));
  for (int j = 0; j < m->nq; ++j) d->qpos[j] = q[j];
  mj_kinematics(m, d.get());
  const int ee = mj_name2id(m, mjOBJ_SITE, "ee");
  return PoseXmat(d->site_xpos + 3 * ee, d->site_xmat + 9 * ee);
}

}  // namespace stylecost
