// The collision world: the arm, the static obstacles and which shape pairs are checked. A
// plain description (no FCL): sim/ builds it from a MuJoCo scene, core/world_io.h reads and
// writes it as JSON (so that core's tests and tools need no MuJoCo), core/collision/ measures
// distances in it.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/kinematics.h"

namespace stylecost {

// The arm, the static obstacles and which shape pairs are checked. Shape index i < robot.shapes
// size is an arm shape; otherwise obstacle i - robot.shapes.size(). Immutable once built.
struct CollisionWorld {
  RobotModel robot;
  std::vector<Shape> obstacles;           // static, pose in the world frame
  std::vector<std::array<int, 2>> pairs;  // [a, b]: a is an arm shape, b an arm or obstacle shape

  int num_shapes() const { return static_cast<int>(robot.shapes.size() + obstacles.size()); }
  const Shape& shape(int i) const;
  bool IsArmShape(int i) const { return i < static_cast<int>(robot.shapes.size()); }
  std::string PairName(int p) const;  // "forearm_g / vase"
};

// Every arm-obstacle pair and every arm-arm pair whose bodies are neither the same nor parent
// and child. sim/ builds its own list with MuJoCo's contact filters; this one is for tests.
std::vector<std::array<int, 2>> DefaultPairs(const RobotModel& robot, size_t num_obstacles);

}  // namespace stylecost
