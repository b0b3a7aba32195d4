# core: trajectories, costs (SSD, featurized, neural), kinematics, the collision world's
# description and its JSON files. Eigen and nlohmann_json only: no MuJoCo, FCL or Ipopt.
add_library(stylecost_core
  trajectory.cc cost.cc kinematics.cc interpolation.cc gradient_check.cc file_util.cc
  trajectory_io.cc style_features.cc hand_profile.cc motion_context.cc motion_descriptors.cc neural_cost.cc
  world.cc world_io.cc names.cc dir_lock.cc
  process.cc)
target_include_directories(stylecost_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(stylecost_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)

add_subdirectory(collision)
add_subdirectory(planning)
