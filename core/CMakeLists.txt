# core: trajectories, costs, kinematics, collision (FCL) and the optimizer (Ipopt). No MuJoCo.
add_library(stylecost_core
  trajectory.cc cost.cc kinematics.cc interpolation.cc collision.cc
  constraints.cc optimizer.cc gradient_check.cc ik.cc file_util.cc trajectory_io.cc
  style_features.cc neural_cost.cc)
target_include_directories(stylecost_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(stylecost_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE fcl PkgConfig::IPOPT)
