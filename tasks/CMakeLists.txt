# tasks: task files (YAML), inverse kinematics of their poses, random instance generation.
add_library(stylecost_tasks task.cc robot_file.cc yaml_util.cc)
target_link_libraries(stylecost_tasks PUBLIC stylecost_sim stylecost_collision yaml-cpp)
target_compile_definitions(stylecost_tasks PUBLIC
  STYLECOST_ASSETS_DIR="${STYLECOST_ASSETS_DIR}" STYLECOST_TASKS_DIR="${STYLECOST_TASKS_DIR}")
