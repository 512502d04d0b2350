# A third party's gait plugin, built only against the installed gaitlab package.
# This is what the README's "Write your own plugin" section walks through.
cmake_minimum_required(VERSION 3.25)
project(tetrapod_gait LANGUAGES CXX)
# No C++ standard set here: gaitlab::core asks for the C++20 its headers need.

find_package(gaitlab REQUIRED)

# The module: gaitlab-gait-tetrapod.so in build/plugins, found through GAITLAB_PLUGIN_PATH.
gaitlab_add_plugin(NAME tetrapod KIND gait SOURCES tetrapod_gait.cpp
  OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/plugins)

# Its unit test, written with gaitlab's test kit.
enable_testing()
add_executable(tetrapod_gait_test test/tetrapod_gait_test.cpp)
target_link_libraries(tetrapod_gait_test PRIVATE gaitlab::testing GTest::gtest_main)
target_compile_definitions(tetrapod_gait_test PRIVATE
  TETRAPOD_MODULE="$<TARGET_FILE:gaitlab_gait_tetrapod>")
add_dependencies(tetrapod_gait_test gaitlab_gait_tetrapod)
include(GoogleTest)
gtest_discover_tests(tetrapod_gait_test)
