find_package(PNG REQUIRED)
add_executable(gaitlab main.cpp crosscheck.cpp new_plugin.cpp plots.cpp replay.cpp robot_info.cpp study.cpp study_slurm.cpp
  terrain_convert.cpp)
target_link_libraries(gaitlab PRIVATE gaitlab_core CLI11::CLI11 spdlog::spdlog PNG::PNG gaitlab_warnings)
# Find libgaitlab_core (and through it the built-in plugins) next to the binary once installed.
set_target_properties(gaitlab PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS gaitlab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# Writes a module's manifest at build time (gaitlab_add_plugin); installed and exported as
# gaitlab::manifest for plugins built against the package.
add_executable(gaitlab_manifest manifest_main.cpp)
target_link_libraries(gaitlab_manifest PRIVATE gaitlab_core gaitlab_warnings)
set_target_properties(gaitlab_manifest PROPERTIES OUTPUT_NAME gaitlab-manifest EXPORT_NAME manifest
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS gaitlab_manifest EXPORT gaitlabTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The plotting scripts: found in share/gaitlab once installed, else in the source tree.
install(PROGRAMS ${PROJECT_SOURCE_DIR}/tools/plot_run.py ${PROJECT_SOURCE_DIR}/tools/plot_study.py
  ${PROJECT_SOURCE_DIR}/tools/plot_crosscheck.py
  DESTINATION ${CMAKE_INSTALL_DATADIR}/gaitlab)
install(FILES ${PROJECT_SOURCE_DIR}/tools/plotkit.py DESTINATION ${CMAKE_INSTALL_DATADIR}/gaitlab)

# The replay page's player: replay/player.js and three.js bundled into one script by esbuild
# (npm packages pinned by replay/package-lock.json, installed by tools/setup). Without them
# the build goes on and `gaitlab run` says why it wrote no replay.html.
set(GAITLAB_REPLAY_DIR ${PROJECT_SOURCE_DIR}/replay)
set(GAITLAB_REPLAY_BUNDLE ${CMAKE_BINARY_DIR}/share/gaitlab/replay/player.bundle.js)
target_compile_definitions(gaitlab PRIVATE GAITLAB_BUILD_REPLAY_BUNDLE="${GAITLAB_REPLAY_BUNDLE}")
if(EXISTS ${GAITLAB_REPLAY_DIR}/node_modules/.bin/esbuild)
  add_custom_command(OUTPUT ${GAITLAB_REPLAY_BUNDLE}
    COMMAND ${GAITLAB_REPLAY_DIR}/node_modules/.bin/esbuild ${GAITLAB_REPLAY_DIR}/player.js
      --bundle --minify --format=iife --target=es2020 --log-level=warning
      --outfile=${GAITLAB_REPLAY_BUNDLE}
    DEPENDS ${GAITLAB_REPLAY_DIR}/player.js ${GAITLAB_REPLAY_DIR}/package-lock.json
    COMMENT "Bundling the replay player")
  add_custom_target(gaitlab_replay_player ALL DEPENDS ${GAITLAB_REPLAY_BUNDLE})
  install(FILES ${GAITLAB_REPLAY_BUNDLE} DESTINATION ${CMAKE_INSTALL_DATADIR}/gaitlab/replay)
else()
  message(STATUS "replay/node_modules missing (tools/setup installs it): no replay player")
endif()
