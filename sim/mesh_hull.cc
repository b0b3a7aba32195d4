#include "sim/mesh_hull.h"

#include <mujoco/mujoco.h>

#include <vector>

#include "core/error.h"
#include "sim/mujoco_model.h"

namespace stylecost {

std::shared_ptr<const ConvexHull> MeshHull(const mjModel* m, int mesh, std::string* error) {
  if (mesh < 0 || mesh >= m->nmesh) {
    *error = "names no mesh";
    return nullptr;
  }
  const int adr = m->mesh_graphadr[mesh];
  if (adr < 0) {
    *error = "mesh '" + MjName(m, mjOBJ_MESH, mesh) +
             "' has no convex hull (MuJoCo computes one for a mesh of at least 4 vertices that "
             "are not coplanar, unless <compiler convexhull=\"false\">)";
    return nullptr;
  }
  const int* graph = m->mesh_graph + adr;
  const int nv = graph[0], nf = graph[1];
  const int* globalid = graph + 2 + nv;
  const int* faces = graph + 2 + 3 * nv + 3 * nf;
  const float* vert = m->mesh_vert + 3 * m->mesh_vertadr[mesh];
  auto hull = std::make_shared<ConvexHull>();
  std::vector<int> local(m->mesh_vertnum[mesh], -1);
  for (int i = 0; i < nv; ++i) {
    const int g = globalid[i];
    local[g] = i;
    hull->vertices.emplace_back(vert[3 * g], vert[3 * g + 1], vert[3 * g + 2]);
  }
  for (int f = 0; f < nf; ++f)
    hull->faces.push_back({local[faces[3 * f]], local[faces[3 * f + 1]], local[faces[3 * f + 2]]});
  try {
    hull->Finish("mesh '" + MjName(m, mjOBJ_MESH, mesh) + "'");
  } catch (const InputError& e) {
    *error = e.what();
    return nullptr;
  }
  return hull;
}

}  // namespace stylecost
