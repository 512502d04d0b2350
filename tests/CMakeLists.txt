include(GoogleTest)
add_subdirectory(plugin_fixtures)

# Core unit tests: one binary, run test by test so ctest spreads them over both cores.
file(GLOB GAITLAB_CORE_TESTS CONFIGURE_DEPENDS core/*.cpp)
add_executable(gaitlab_core_tests ${GAITLAB_CORE_TESTS})
target_link_libraries(gaitlab_core_tests PRIVATE gaitlab_core gaitlab_testing GTest::gtest GTest::gtest_main
  gaitlab_warnings)
target_compile_definitions(gaitlab_core_tests PRIVATE
  GAITLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GAITLAB_FIXTURE_DIR="${GAITLAB_FIXTURE_DIR}"
  GAITLAB_BUILD_PLUGIN_DIR="${GAITLAB_BUILD_PLUGIN_DIR}"
  GAITLAB_CLI="$<TARGET_FILE:gaitlab>")
add_dependencies(gaitlab_core_tests gaitlab_test_fixtures gaitlab
  gaitlab_gait_wave gaitlab_gait_ripple gaitlab_gait_tripod gaitlab_terrain_flat)
gtest_discover_tests(gaitlab_core_tests DISCOVERY_TIMEOUT 60)
# GCC 12 flags malloc/free inside replaced operator new/delete as mismatched: they are not.
set_source_files_properties(core/alloc_counter.cpp PROPERTIES COMPILE_OPTIONS -Wno-mismatched-new-delete)
