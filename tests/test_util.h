// Shared helpers for the tests above core: shipped scenes (MuJoCo) and the core helpers.
#pragma once

#include <string>

#include "sim/mujoco_model.h"
#include "tasks/task.h"
#include "tests/core/core_test_util.h"

namespace stylecost::test {

inline std::string ScenePath(const std::string& name) {
  return DefaultAssetsDir() + "/scenes/" + name + "/scene.xml";
}

}  // namespace stylecost::test
