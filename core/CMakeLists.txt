# core: trajectories, costs, kinematics, collision (FCL) and the optimizer (Ipopt). No MuJoCo.
add_library(stylecost_core
  trajectory.cc cost.cc kinematics.cc interpolation.cc collision.cc
  constraints.cc optimizer.cc gradient_check.cc ik.cc file_util.cc trajectory_io.cc
  style_features.cc neural_cost.cc)
target_include_directories(stylecost_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(stylecost_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE fcl PkgConfig::IPOPT)
# The condensed KKT solver builds on Ipopt's internal headers (core/third_party/ipopt, taken from
# Debian's source of Ipopt 3.11.9): only for that version; otherwise Ipopt uses MUMPS.
if(IPOPT_VERSION VERSION_EQUAL 3.11.9)
  target_sources(stylecost_core PRIVATE kkt_solver.cc)
  target_compile_definitions(stylecost_core PUBLIC STYLECOST_CONDENSED_KKT=1)
  target_link_libraries(stylecost_core PUBLIC PkgConfig::IPOPT PRIVATE PkgConfig::LAPACK)
else()
  message(WARNING "Ipopt ${IPOPT_VERSION} is not 3.11.9: planning uses MUMPS (slower)")
endif()
