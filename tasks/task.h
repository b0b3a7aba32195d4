// Task files: a scene and start/goal instances, split into train and held_out.
//
//   scene: carry              # assets/scenes/<name>/scene.xml, or a path to an .xml file
//   robot: jaco7              # whose joints `joints: [...]` lists are (optional, default jaco7)
//   T: 10                     # waypoints (optional, default 10)
//   duration: 3.0             # seconds (optional, default 3)
//   instances:
//     train:
//       - name: left_to_right
//         start: {joints: [0, 0.6, 0, 1.6, 0, 0.9, 0]}            # radians, the task's robot
//         start: {joints: {jaco7: [...], panda: [...]}}          # or per robot
//         goal: {ee: {position: [0.4, -0.4, 0.95], direction: [1, 0, 0]}}
//     held_out: [...]
//   generator:                # region for random instances
//     start: {min: [x, y, z], max: [x, y, z]}
//     goal: {min: [...], max: [...]}
//     orientation: {quat: [w, x, y, z]} | {direction: [x, y, z]}
//
// End-effector poses are in the world frame (m); `quat` is the ee site frame (w, x, y, z);
// `direction` is where the hand points (site z axis), roll left free.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/collision/ik.h"
#include "sim/mujoco_model.h"

namespace stylecost {

struct PoseSpec {
  std::optional<Eigen::VectorXd> joints;  // radians, for the task's robot (Task::robot)
  std::map<std::string, Eigen::VectorXd> joints_by_robot;  // joints: {jaco7: [...], panda: [...]}
  std::optional<EeTarget> ee;
  std::string where;  // "tasks/data/carry.yaml:12: instances.train[0].goal"
};

struct InstanceSpec {
  std::string name;
  std::string split;  // "train" or "held_out"
  PoseSpec start, goal;
};

struct GeneratorSpec {
  bool defined = false;
  Eigen::Vector3d start_min, start_max, goal_min, goal_max;  // world, m
  EeTarget orientation;                                      // position unused
  std::string where;
};

struct Task {
  std::string name;             // file stem ("carry")
  std::string file;             // path of the task file
  std::string scene;            // scene name as written
  std::string scene_path;       // resolved MJCF path
  std::string robot = "jaco7";  // whose joints a plain `joints: [...]` list gives
  int T = 10;
  double duration = 3.0;
  std::vector<InstanceSpec> instances;  // train first, then held_out
  GeneratorSpec generator;
};

// A start/goal pair in joint space, ready to plan.
struct Instance {
  std::string name, split;
  Eigen::VectorXd start, goal;  // radians
};

// Directory holding robots/ and scenes/; the built-in default unless overridden.
std::string DefaultAssetsDir();
// Directory of the shipped task files (carry.yaml, place.yaml, handover.yaml).
std::string DefaultTasksDir();
// How a trajectory file names its scene, so that a moved checkout or a colleague's file still
// works: a shipped scene (DefaultAssetsDir()/scenes/NAME/scene.xml) by its NAME, another by its
// path relative to the file's folder.
std::string SceneReference(const std::string& scene_path, const std::string& file_path);
// The MJCF path a file's "scene" names: a shipped NAME, a path relative to the file's folder,
// or an absolute path (one into another checkout's assets/scenes/NAME/ falls back to the
// shipped NAME when it does not exist here).
std::string ResolveSceneReference(const std::string& ref, const std::string& file_path);

// Resolves "carry" to DefaultTasksDir()/carry.yaml; paths are kept as they are.
std::string ResolveTaskPath(const std::string& name_or_path);

// Parses and validates a task file. Throws InputError "file:line: key: what was expected".
Task LoadTask(const std::string& path, const std::string& assets_dir = DefaultAssetsDir());

// The IK seed experiments and training resolve task instances with, whatever their own seed:
// the seed varies the learning, never the task. (On the Panda and the UR5e the solve from home
// falls back to random restarts for every shipped instance, so an experiment's seed 2 gave
// another task than its seed 1, and one it could not plan; the Jaco's solves never restart.)
constexpr uint64_t kInstanceIkSeed = 1;

// Solves every pose (IK for end-effector poses, the goal seeded from the start), checking
// limits and clearance. Throws InputError naming the file, line and field of a pose that is
// unreachable, outside the limits or in collision. Deterministic for a seed.
std::vector<Instance> ResolveInstances(const Task& task, const CollisionWorld& world,
                                       uint64_t seed = 1, const IkOptions& ik = {});

// N random instances: start and goal positions uniform in the generator's boxes, orientation
// as given, solved by IK (seeded), collision-free with the IK clearance, start and goal at least
// 0.15 m apart. Reproducible from the seed. Throws InputError when the task has no generator.
// What the generator drew on the way (GenerateInstances' *stats).
struct GenerateStats {
  int draws = 0;        // start/goal position pairs drawn
  int too_close = 0;    // start and goal nearer than 0.15 m
  int unreachable = 0;  // a start or goal IK could not reach collision-free within limits
};
std::vector<Instance> GenerateInstances(const Task& task, const CollisionWorld& world, int n,
                                        uint64_t seed, const IkOptions& ik = {},
                                        GenerateStats* stats = nullptr);

// Writes a task file with the given joint-space instances (atomic).
void WriteTaskFile(const std::string& path, const Task& task, const std::vector<Instance>& inst,
                   const std::vector<std::string>& joint_names);

}  // namespace stylecost
