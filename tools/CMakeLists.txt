# tools: the stylecost program (cli/) and its benchmark subcommands (bench/). The subcommands are
# a library so that the tests can call them; the report script (tools/cli/report.py) is run from
# here, never from a library below. Map of the rooms: tools/README.md.
# What the subcommands and the studio share (tools/cli/command_util.h).
add_library(stylecost_cli_util cli/command_util.cc)
target_include_directories(stylecost_cli_util PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(stylecost_cli_util PUBLIC stylecost_runner PRIVATE stylecost_sim)
add_subdirectory(studio)
add_library(stylecost_commands cli/commands.cc cli/train_command.cc cli/pretrain_command.cc cli/run_commands.cc
  cli/plan_commands.cc cli/studio_command.cc cli/subcommands.cc cli/report_script.cc cli/sweep_commands.cc
  bench/bench_commands.cc bench/bench_plan.cc bench/bench_queries.cc bench/bench_learners.cc bench/bench_pools.cc
  bench/bench_distances.cc)
target_include_directories(stylecost_commands PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(stylecost_commands PUBLIC stylecost_runner CLI11::CLI11 stylecost_cli_util PRIVATE
  stylecost_sim stylecost_studio)
target_compile_definitions(stylecost_commands PRIVATE STYLECOST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The program stays at build/tools/stylecost.
add_executable(stylecost cli/main.cc)
target_link_libraries(stylecost PRIVATE stylecost_commands)

# The Python module `stylecost` (tools/python/README.md).
add_subdirectory(python)
if(STYLECOST_FUZZ)
  add_subdirectory(fuzz)
endif()
