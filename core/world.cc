#include "core/world.h"

namespace stylecost {

const Shape& CollisionWorld::shape(int i) const {
  const int na = static_cast<int>(robot.shapes.size());
  return i < na ? robot.shapes[i] : obstacles.at(i - na);
}

std::string CollisionWorld::PairName(int p) const {
  return shape(pairs[p][0]).name + " / " + shape(pairs[p][1]).name;
}

std::vector<std::array<int, 2>> DefaultPairs(const RobotModel& robot, size_t num_obstacles) {
  std::vector<std::array<int, 2>> pairs;
  const int na = static_cast<int>(robot.shapes.size());
  for (int a = 0; a < na; ++a) {
    for (int b = a + 1; b < na; ++b) {
      const int ba = robot.shapes[a].body, bb = robot.shapes[b].body;
      if (ba == bb || robot.bodies[ba].parent == bb || robot.bodies[bb].parent == ba) continue;
      pairs.push_back({a, b});
    }
    for (size_t o = 0; o < num_obstacles; ++o) pairs.push_back({a, na + static_cast<int>(o)});
  }
  return pairs;
}

}  // namespace stylecost
