// mjData owned by a unique_ptr (internal to sim/: only sim/ sees MuJoCo's types).
#pragma once

#include <mujoco/mujoco.h>

#include <memory>

namespace stylecost {

struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

}  // namespace stylecost
