# tools: the stylecost command-line program.
add_executable(stylecost stylecost.cc commands.cc)
target_link_libraries(stylecost PRIVATE stylecost_learn CLI11::CLI11)
