find_package(Catch2 2 REQUIRED)
include(Catch)
add_executable(stylecost_tests
  core/cost_test.cc core/style_cost_test.cc core/kinematics_test.cc core/gradient_test.cc core/optimizer_test.cc
  learn/learn_test.cc learn/experiment_test.cc sim/mujoco_model_test.cc sim/executor_test.cc sim/render_test.cc tasks/task_test.cc tools/cli_test.cc)
target_link_libraries(stylecost_tests PRIVATE stylecost_learn mujoco::mujoco Catch2::Catch2WithMain)
target_include_directories(stylecost_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(stylecost_tests PRIVATE
  STYLECOST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  STYLECOST_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  STYLECOST_BINARY="$<TARGET_FILE:stylecost>")
add_dependencies(stylecost_tests stylecost)
# -w NoTests: a CTest entry whose name matches no test case fails instead of passing.
catch_discover_tests(stylecost_tests EXTRA_ARGS -w NoTests)
