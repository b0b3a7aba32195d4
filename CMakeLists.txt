cmake_minimum_required(VERSION 3.25)
project(stylecost VERSION 0.5.0 LANGUAGES CXX)

# Layers, dependencies pointing one way: core <- sim <- tasks <- learn <- tools.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The libraries also go into the Python module (tools/python), a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# ccache when installed (tools/scripts/bootstrap.sh installs it): rebuilds after a branch switch
# or in a second build directory (.ci/run's MUMPS build) reuse identical compilations.
find_program(STYLECOST_CCACHE ccache)
if(STYLECOST_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${STYLECOST_CCACHE}")
endif()
# Fuzzing build (tools/fuzz/fuzz.sh): clang, coverage and AddressSanitizer everywhere.
option(STYLECOST_FUZZ "Build the libFuzzer harnesses in tools/fuzz (needs clang)" OFF)
if(STYLECOST_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "STYLECOST_FUZZ needs clang (CMAKE_CXX_COMPILER=clang++-14)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address)
endif()

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fcl 0.7 REQUIRED)          # target: fcl (do not use pkg-config fcl: it forces -std=c++11)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
pkg_check_modules(LAPACK REQUIRED IMPORTED_TARGET lapack)  # banded Cholesky of the KKT system
find_package(mujoco 2.2 REQUIRED)
find_package(tinyxml2 REQUIRED)          # composes robots into scenes (sim/scene_compose.cc)
# Debian's mujoco target names a missing qhull include dir; drop it so generation succeeds.
get_target_property(_mj_inc mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
list(FILTER _mj_inc EXCLUDE REGEX "qhull")
set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_mj_inc}")
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)  # link OSMesa, never libEGL
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavcodec libavformat libswscale libavutil)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
find_package(Threads REQUIRED)
find_package(yaml-cpp REQUIRED)          # target: yaml-cpp
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

# Where the shipped models and task files live (compiled in: run from this checkout).
set(STYLECOST_ASSETS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/assets")
set(STYLECOST_TASKS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/tasks/data")

add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(tasks)
add_subdirectory(learn)
add_subdirectory(tools)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
