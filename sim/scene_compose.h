// Robots as data (issue 26): a scene holds the task's furniture, a robot is an MJCF or URDF arm,
// and the two are composed into one MJCF model here.
//
// A scene that takes a robot has, in its <worldbody>:
//   <body name="robot_mount" pos="0 0 0.75"/>   where the arm's base stands (world frame)
//   <body name="payload"> geoms </body>          what the hand holds, in the end-effector frame
//                                                (z: where the hand points); optional
// Composition (tinyxml2, in memory): both files' <include>s are expanded (relative to each
// file's folder) and their asset files made absolute; the robot's top-level sections come
// first (its <compiler> sets the angle unit for both: write quat in scenes), then the
// scene's; the robot's root bodies go into robot_mount, the payload body into the
// end-effector's body at the end-effector frame, and sites "ee" and "base" are added where
// the robot spec names them. A URDF is converted by MuJoCo first (mj_loadXML, then
// mj_saveLastXML). A scene without robot_mount holds its own arm and is loaded as it is.
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

namespace stylecost {

// A frame on the arm: a site of the model, or a body and a pose in it.
struct RobotFrame {
  std::string site;                                    // a site's name, or empty
  std::string body;                                    // a body's name (with pos, quat), or empty
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();       // in the body frame, m
  Eigen::Vector4d quat = Eigen::Vector4d(1, 0, 0, 0);  // w, x, y, z
  bool defined() const { return !site.empty() || !body.empty(); }
};

// What a robot file says (tasks/robot_file.h reads it), in plain terms.
struct RobotSpec {
  std::string name;      // "panda"
  std::string file;      // the robot file (YAML), for messages and the manifest
  std::string model;     // its MJCF or URDF file (absolute)
  RobotFrame ee;         // the end effector: its z axis is where the hand points
  RobotFrame base;       // the radius and height reference (default: the first body's origin)
  Eigen::VectorXd home;  // radians; empty: the model's "home" keyframe, else zeros
  std::vector<std::pair<std::string, std::string>> ignore;  // body pairs never collided
  // Where the base stands relative to the scene's robot_mount (an adapter plate, a pedestal):
  // m and w, x, y, z.
  Eigen::Vector3d mount_pos = Eigen::Vector3d::Zero();
  Eigen::Vector4d mount_quat = Eigen::Vector4d(1, 0, 0, 0);
  // Joint torque limits (N m) for models without motors (URDFs): one motor per hinge joint.
  Eigen::VectorXd torque_limits;
  // A URDF's mesh folder (absolute; empty: the URDF's own). MuJoCo's URDF importer strips mesh
  // paths to their names ("package://arm/meshes/link.stl" -> "link.stl") and looks them up here.
  std::string meshdir;
};

// True when the scene (with its includes) has a body named robot_mount. Throws InputError for
// a file that is not XML (FILE:LINE).
bool SceneTakesRobot(const std::string& scene_path);

// The composed MJCF text of `robot` standing in `scene_path`. Throws InputError naming the file
// and element (FILE:LINE) for a robot or scene that cannot be composed: no robot_mount, a
// frame's site or body that the model does not have, a site named "ee" or "base" that the spec
// does not name, a model that MuJoCo does not load.
std::string ComposeScene(const std::string& scene_path, const RobotSpec& robot);

// The robot's model as MJCF text with absolute asset paths (a URDF converted), and its MuJoCo
// facts, for check-model and the composer.
struct RobotModelText {
  std::string xml;
  std::vector<std::string> asset_files;  // absolute paths of its mesh, texture, ... files
  std::vector<std::string> joints;       // in model order
  int motors = 0;                        // actuators in the model
};
RobotModelText RobotModelXml(const RobotSpec& robot);

}  // namespace stylecost
