# tools: the stylecost command-line program. Its subcommands are a library so that the tests
# can call them; the report script (tools/report.py) is run from here, never from a library.
add_library(stylecost_commands commands.cc bench_commands.cc bench_queries.cc command_util.cc report_script.cc
  sweep_commands.cc)
target_include_directories(stylecost_commands PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(stylecost_commands PUBLIC stylecost_runner PRIVATE stylecost_sim)
target_compile_definitions(stylecost_commands PRIVATE STYLECOST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(stylecost stylecost.cc)
target_link_libraries(stylecost PRIVATE stylecost_commands CLI11::CLI11)

# The Python module `stylecost` (tools/python/README.md).
add_subdirectory(python)
if(STYLECOST_FUZZ)
  add_subdirectory(fuzz)
endif()
