# The Python module `stylecost` (pybind11 2.10 from Debian's pybind11-dev) for Debian's
# /usr/bin/python3, with numpy. Built into build/python/ (PYTHONPATH=build/python);
# `cmake --install build` copies it into the interpreter's site-packages (STYLECOST_PYTHON_SITE).
set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 CONFIG REQUIRED)
pybind11_add_module(stylecost_python MODULE stylecost_module.cc bindings.cc learning_bindings.cc)
set_target_properties(stylecost_python PROPERTIES OUTPUT_NAME stylecost
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_include_directories(stylecost_python PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(stylecost_python PRIVATE stylecost_commands stylecost_sim)
target_compile_definitions(stylecost_python PRIVATE STYLECOST_VERSION="${PROJECT_VERSION}")
# The interpreter's site-packages for local installs (Debian: /usr/local/lib/python3.11/dist-packages).
execute_process(COMMAND ${Python_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_paths()['platlib'])"
  OUTPUT_VARIABLE _site OUTPUT_STRIP_TRAILING_WHITESPACE)
set(STYLECOST_PYTHON_SITE "${_site}" CACHE PATH "Where cmake --install puts the module")
install(TARGETS stylecost_python LIBRARY DESTINATION ${STYLECOST_PYTHON_SITE})

