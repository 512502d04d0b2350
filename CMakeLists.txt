cmake_minimum_required(VERSION 3.25)
project(gaitlab VERSION 0.1.0 LANGUAGES C CXX)  # C: for find_package(MPI COMPONENTS C), see plugins/

# gaitlab: a headless plugin framework for legged-robot gait analysis.
# The core links Eigen, yaml-cpp and spdlog only; every heavy dependency (Bullet, ODE,
# MuJoCo, PCL, OctoMap) lives in its own plugin so the core builds fast.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GAITLAB_BUILD_TESTS "Build the test suite" ON)
option(GAITLAB_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(GAITLAB_WERROR "Treat warnings in gaitlab's own code as errors" ON)
set(GAITLAB_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")
# The plugins with a heavy dependency, each optional: with one OFF its library is not looked
# for, its module and its tests are not built, and the tests that run it are skipped.
option(GAITLAB_WITH_ODE "Build the ODE physics backend (libode-dev)" ON)
option(GAITLAB_WITH_BULLET "Build the Bullet physics backend (libbullet-dev)" ON)
option(GAITLAB_WITH_MUJOCO "Build the MuJoCo physics backend (libmujoco-dev)" ON)
option(GAITLAB_WITH_PCL "Build the point-cloud terrain (libpcl-dev)" ON)
option(GAITLAB_WITH_OCTOMAP "Build the OctoMap terrain (liboctomap-dev)" ON)
# The Python package (pybind11-dev, python3-pybind11): not in a sanitizer build, whose
# extension an uninstrumented interpreter could not load.
option(GAITLAB_WITH_PYTHON "Build the Python package gaitlab (pybind11-dev)" ON)

include(GNUInstallDirs)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(urdfdom REQUIRED)  # liburdfdom-dev: robots from URDF (core/src/robot/urdf_import.cpp)
find_package(assimp REQUIRED)   # libassimp-dev: bounding boxes of mesh collisions (core/src/robot/mesh_bounds.cpp)
find_package(Threads REQUIRED)
# libboost-math-dev, header-only: the crosscheck's distributions (core/src/study/crosscheck.cpp).
find_package(Boost 1.74 REQUIRED)
# PCL's CMake config on Debian 12 refers to MPI::MPI_C through VTK: the point-cloud plugin
# must call find_package(MPI COMPONENTS C) before find_package(PCL): Debian's PCL pulls MPI::MPI_C in through VTK.

# Warnings for gaitlab's own targets; dependencies come in as SYSTEM includes.
add_library(gaitlab_warnings INTERFACE)
target_compile_options(gaitlab_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${GAITLAB_WERROR}>:-Werror>)

option(GAITLAB_FUZZ "Build the libFuzzer targets (clang only; see tests/fuzz)" OFF)
if(GAITLAB_FUZZ)
  # libFuzzer's coverage instrumentation goes to the code the fuzzers explore only (the core
  # and the terrain plugins they load: tests/fuzz/CMakeLists.txt); the fuzz programs link
  # its main.
  # clang links the sanitizer runtimes into executables only: modules find them at load time.
  set(GAITLAB_PLUGIN_ALLOW_UNDEFINED ON)
endif()

if(GAITLAB_SANITIZE)
  add_compile_options(-fsanitize=${GAITLAB_SANITIZE} -fno-sanitize-recover=all
    -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${GAITLAB_SANITIZE})
endif()

# Where built modules go, so the build tree is a plugin search path of its own.
set(GAITLAB_BUILD_PLUGIN_DIR ${CMAKE_BINARY_DIR}/lib/gaitlab/plugins)
set(GAITLAB_INSTALL_PLUGIN_DIR ${CMAKE_INSTALL_LIBDIR}/gaitlab/plugins)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

include(cmake/GaitlabAddPlugin.cmake)

add_subdirectory(core)
add_subdirectory(tools/cli)
add_subdirectory(plugins)
if(GAITLAB_WITH_PYTHON AND NOT GAITLAB_SANITIZE)
  add_subdirectory(python)
endif()

# GoogleTest is needed by the installed test kit (gaitlab::testing) even without our tests.
find_package(GTest REQUIRED)
add_subdirectory(testing)

if(GAITLAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(GAITLAB_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()

# The CMake package: find_package(gaitlab) gives gaitlab::core, gaitlab::testing and
# gaitlab_add_plugin().
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/gaitlabConfig.cmake.in
  ${CMAKE_BINARY_DIR}/gaitlabConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gaitlab
  PATH_VARS GAITLAB_INSTALL_PLUGIN_DIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/gaitlabConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/gaitlabConfig.cmake
  ${CMAKE_BINARY_DIR}/gaitlabConfigVersion.cmake cmake/GaitlabAddPlugin.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gaitlab)
install(EXPORT gaitlabTargets NAMESPACE gaitlab::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gaitlab)
# The robots a config can name from anywhere (gaitlab/robot/robot_search.hpp): installed to
# share/gaitlab/robots, linked into the build tree at the same place beside lib/; the
# installed configs keep their robots/ folder as a link to it.
install(DIRECTORY configs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/gaitlab/configs
  PATTERN robots EXCLUDE)
install(DIRECTORY configs/robots/ DESTINATION ${CMAKE_INSTALL_DATADIR}/gaitlab/robots)
# The worked plugin example (a gait, its kit test, its CMakeLists), as docs/plugins.md walks
# through it; the downstream test builds this installed copy.
install(DIRECTORY tests/external_plugin/ DESTINATION ${CMAKE_INSTALL_DATADIR}/gaitlab/examples/plugin
  PATTERN downstream_test.sh EXCLUDE)
install(CODE "file(CREATE_LINK ../robots
  \$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/gaitlab/configs/robots SYMBOLIC)")
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/share/gaitlab)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/configs/robots ${CMAKE_BINARY_DIR}/share/gaitlab/robots
  SYMBOLIC)
