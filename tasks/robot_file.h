// Robot files (issue 26): a short YAML file beside an MJCF or URDF arm.
//
//   name: panda                          # optional; default the file's stem
//   model: panda.xml                     # MJCF or URDF, relative to this file
//   source: Franka ... (where the kinematics come from)
//   end_effector: {site: ee}             # or {body: link7, pos: [0, 0, 0.2], quat: [w, x, y, z]}
//   base: {site: base}                   # or {body: link0}; default: the first body's origin
//   home: [0, -0.3, 0, -2.2, 0, 2.0, 0.8]   # radians; default: the model's "home" keyframe
//   ignore_collisions: [[link0, link1]]  # body pairs never collided
//   torque_limits: [87, 87, ...]         # N m, for a model without motors (a URDF)
//   mount: {pos: [-0.1, 0, 0], quat: [1, 0, 0, 0]}   # the base relative to the scene's
//                                        # robot_mount (an adapter plate); default none
//
// A robot is named by its file's stem in DefaultAssetsDir()/robots ("panda"), or by a path.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "sim/mujoco_model.h"

namespace stylecost {

// The robot used when none is named.
constexpr const char* kDefaultRobot = "jaco7";

// "panda" -> DefaultAssetsDir()/robots/panda.yaml; a path (with '/' or ending in .yaml) is kept,
// relative to `relative_to`'s folder when given. Throws InputError naming the robots shipped
// when a name is not one of them.
std::string ResolveRobotPath(const std::string& name_or_path, const std::string& relative_to = "");
// The shipped robots' names, sorted.
std::vector<std::string> ShippedRobots();

// Reads and checks a robot file. Throws InputError "FILE:LINE: key: what was expected".
RobotSpec ReadRobotFile(const std::string& path);

// The model of a task's scene with a robot in it: a scene that takes a robot gets `robot`
// (a name or a robot file; empty: kDefaultRobot); a scene with its own arm is loaded as it is
// (a robot named for it is an error naming both).
std::shared_ptr<const MujocoModel> LoadScene(const std::string& scene_path,
                                             const std::string& robot = "");

// How a trajectory file names its robot: a shipped robot by name, another robot file by its
// path relative to the file's folder (file_path "/": absolute); empty for a scene that holds
// its own arm.
std::string RobotReference(const RobotSpec& robot, const std::string& file_path);

// FNV-1a (64-bit, hex) of the robot file's and its model's bytes: the manifest's record of it.
std::string RobotHash(const RobotSpec& robot);

}  // namespace stylecost
