# gaitlab::testing: the plugin test kit, installed for third parties' unit tests.
# The reference hexapod's robot file is compiled in, so tests need no paths.
file(READ ${PROJECT_SOURCE_DIR}/configs/robots/hexapod.yaml GAITLAB_REFERENCE_HEXAPOD_YAML)
# And the robots a plugin should meet besides it: the sample quadruped, the hexapod whose legs
# extend along +-y, and a robot of the zoo (8 legs, turned joint frames).
file(READ ${PROJECT_SOURCE_DIR}/configs/robots/quadruped.urdf GAITLAB_SAMPLE_QUADRUPED_URDF)
file(READ ${PROJECT_SOURCE_DIR}/configs/robots/hexapod_sideways.urdf GAITLAB_SIDEWAYS_HEXAPOD_URDF)
file(READ ${PROJECT_SOURCE_DIR}/configs/robots/zoo_octopod.urdf GAITLAB_ZOO_OCTOPOD_URDF)
configure_file(src/reference_hexapod.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/reference_hexapod.cpp @ONLY)

# Static: a test links GoogleTest once, itself (Debian ships only libgtest.a). A shared kit
# would carry a second copy of gtest inside it and export its symbols, so a test would hold
# two registries of tests and flags.
add_library(gaitlab_testing STATIC src/plugin_test_kit.cpp ${CMAKE_CURRENT_BINARY_DIR}/reference_hexapod.cpp)
add_library(gaitlab::testing ALIAS gaitlab_testing)
set_target_properties(gaitlab_testing PROPERTIES EXPORT_NAME testing POSITION_INDEPENDENT_CODE ON)
target_include_directories(gaitlab_testing PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(gaitlab_testing PUBLIC gaitlab_core GTest::gtest PRIVATE gaitlab_warnings)
install(TARGETS gaitlab_testing EXPORT gaitlabTestingTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/gaitlab DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT gaitlabTestingTargets NAMESPACE gaitlab:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gaitlab)
