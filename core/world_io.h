// World files (JSON, format "stylecost.world", version 1): a CollisionWorld written out exactly
// (bodies, joints, limits, shapes, end effector, base, home, obstacles, checked pairs). sim/
// builds worlds from MuJoCo scenes; a world file lets core and its tests run without MuJoCo.
// Poses are 3 x 4 [R | t] row-major (metres); doubles round-trip exactly.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/world.h"

namespace stylecost {

// "sphere", "capsule", "cylinder", "box" or "convex" (with "vertices" and "faces", flat): the
// names world files use.
const char* ShapeTypeName(Shape::Type t);

nlohmann::json ToJson(const CollisionWorld& w);
// Throws InputError naming `what` and the field for a malformed world.
CollisionWorld WorldFromJson(const nlohmann::json& j, const std::string& what);

// Written atomically.
void WriteWorldFile(const std::string& path, const CollisionWorld& w);
CollisionWorld ReadWorldFile(const std::string& path);

}  // namespace stylecost
