# sim: MuJoCo. Loads models, builds core's kinematic and collision descriptions from them, and
# checks paths with MuJoCo's own collision detection.
add_library(stylecost_sim mujoco_model.cc executor.cc)
target_link_libraries(stylecost_sim PUBLIC stylecost_core PRIVATE mujoco::mujoco)
