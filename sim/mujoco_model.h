// A MuJoCo model of the arm in a scene, and the bridge to core's descriptions.
// MuJoCo's error and warning hooks are process-wide; this module installs handlers that throw
// (errors) and record (warnings), so MuJoCo never prints, waits for Enter, writes MUJOCO_LOG.TXT
// or exits.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "core/world.h"
#include "sim/scene_compose.h"

struct mjModel_;

namespace stylecost {

// Installs the handlers (idempotent, thread-safe), and a contact filter that applies MuJoCo's
// own rules plus a box pre-test (same contacts, less narrow phase). Called by
// MujocoModel::Load.
void InstallMujocoHandlers();
// Warnings MuJoCo reported since the last call (this thread).
std::vector<std::string> TakeMujocoWarnings();

class MujocoModel {
 public:
  // Loads an MJCF file. Throws InputError naming the file and MuJoCo's message (with its line)
  // when it does not load, or when it is not an arm stylecost can use (hinge joints only, an
  // `ee` site, supported collision shapes).
  static std::shared_ptr<const MujocoModel> Load(const std::string& path);
  // Composes `robot` into a scene that takes one (sim/scene_compose.h) and loads the result.
  // Errors name the robot file, the scene or the model file and line. The robot's home (when
  // given) replaces the model's keyframe.
  static std::shared_ptr<const MujocoModel> Load(const std::string& scene_path,
                                                 const RobotSpec& robot);
  ~MujocoModel();
  MujocoModel(const MujocoModel&) = delete;
  MujocoModel& operator=(const MujocoModel&) = delete;

  const mjModel_* model() const { return m_; }
  const std::string& path() const { return path_; }
  const std::string& name() const { return name_; }
  // Joints no motor drives (execution needs one on each; a URDF's robot file gives
  // torque_limits).
  std::vector<std::string> JointsWithoutMotor() const;
  // The robot composed into the scene (empty name: the scene holds its own arm).
  const RobotSpec& robot_spec() const { return robot_; }
  // Arm kinematics, obstacles and the shape pairs MuJoCo would collide (contype/conaffinity,
  // same-weld and parent filters, <exclude>), in core's terms.
  const CollisionWorld& world() const { return world_; }

 private:
  MujocoModel() = default;
  void Build();
  mjModel_* m_ = nullptr;
  std::string path_, name_;
  RobotSpec robot_;
  CollisionWorld world_;
};

// MuJoCo's own collision detection (independent of FCL) along the interpolated path of x
// (D x T), `per_segment` points per segment.
struct MujocoPathCheck {
  int colliding_points = 0;   // path points with at least one penetrating contact
  double min_distance = 0;    // most negative contact distance seen (0 if none), m
  std::string first_contact;  // "forearm_g / vase at phase 3.25"
};
MujocoPathCheck CheckPathWithMujoco(const MujocoModel& model, const Eigen::MatrixXd& x,
                                    int per_segment);
// MuJoCo's contacts at one configuration (with the model's margins), by geom name; dist in m.
struct MujocoContact {
  std::string geom1, geom2;
  double dist = 0;
};
std::vector<MujocoContact> MujocoContactList(const MujocoModel& model, const Eigen::VectorXd& q);
// Penetrating contacts at one configuration ("geom1 / geom2 (-0.01 m)").
std::vector<std::string> MujocoContacts(const MujocoModel& model, const Eigen::VectorXd& q);
// End-effector pose from MuJoCo (for cross-checks against core's forward kinematics).
Eigen::Isometry3d MujocoEePose(const MujocoModel& model, const Eigen::VectorXd& q);

// The name of MuJoCo object `id` of type `type` (an mjtObj), or, for an unnamed object, a
// generated one: "world" for body 0, else "<kind>#<id>" ("body#5", "geom#12"). MuJoCo accepts
// unnamed bodies, geoms and cameras; mj_id2name returns NULL for them.
std::string MjName(const mjModel_* m, int type, int id);

}  // namespace stylecost
