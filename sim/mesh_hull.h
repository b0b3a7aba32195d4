// The convex hulls MuJoCo computes for mesh geoms, as core's ConvexHull (the shape a mesh
// collides as, in MuJoCo and in the planner).
#pragma once

#include <memory>
#include <string>

#include "core/kinematics.h"

struct mjModel_;

namespace stylecost {

// The hull of mesh `mesh` (mesh_graph: numvert, numface, vert_edgeadr, vert_globalid,
// edge_localid, face_globalid), in the geom's frame, metres. Null with *error set when there is
// none (a mesh index out of range, no graph) or it is not a valid hull.
std::shared_ptr<const ConvexHull> MeshHull(const mjModel_* m, int mesh, std::string* error);

}  // namespace stylecost
