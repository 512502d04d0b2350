# Fuzz targets (fuzz_targets.cpp): one per loader. Every build replays the kept inputs
# (corpus/ seeds and regressions/, where each input that ever made a target fail is kept);
# the sanitizer build (tools/build asan: clang, GAITLAB_FUZZ) also makes the libFuzzer
# programs that tools/fuzz runs.
set(GAITLAB_FUZZ_TARGET_NAMES heightmap config urdf)
set(GAITLAB_FUZZ_PLUGINS gaitlab_terrain_heightmap)
if(GAITLAB_WITH_PCL)
  list(APPEND GAITLAB_FUZZ_TARGET_NAMES cloud)
  list(APPEND GAITLAB_FUZZ_PLUGINS gaitlab_terrain_pointcloud)
endif()
if(GAITLAB_WITH_OCTOMAP)
  list(APPEND GAITLAB_FUZZ_TARGET_NAMES octomap)
  list(APPEND GAITLAB_FUZZ_PLUGINS gaitlab_terrain_octomap)
endif()

add_library(gaitlab_fuzz_target_lib STATIC fuzz_targets.cpp)
target_link_libraries(gaitlab_fuzz_target_lib PUBLIC gaitlab_core PRIVATE gaitlab_warnings)
target_compile_definitions(gaitlab_fuzz_target_lib PRIVATE
  GAITLAB_BUILD_PLUGIN_DIR="${GAITLAB_BUILD_PLUGIN_DIR}")

add_executable(gaitlab_fuzz_replay replay.cpp)
target_link_libraries(gaitlab_fuzz_replay PRIVATE gaitlab_fuzz_target_lib gaitlab_warnings)
add_dependencies(gaitlab_fuzz_replay ${GAITLAB_FUZZ_PLUGINS})
# Several kept inputs were timeouts (libFuzzer's -timeout=10 per input): replayed, a slow
# one fails by the ctest TIMEOUT instead of hanging the suite. Each replay takes under a
# second in the sanitizer build; 60 s is a bound no fixed input comes near.
# And the valid seeds must still load (must_load.txt): a loader that starts refusing good
# files fails here, where a replay only fails on a crash.
file(STRINGS must_load.txt GAITLAB_MUST_LOAD REGEX "^[a-z]+/")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS must_load.txt)
foreach(t ${GAITLAB_FUZZ_TARGET_NAMES})
  add_test(NAME fuzz_replay_${t} COMMAND gaitlab_fuzz_replay ${t}
    ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
  set_tests_properties(fuzz_replay_${t} PROPERTIES TIMEOUT 60)
  set(seeds "")
  foreach(entry ${GAITLAB_MUST_LOAD})
    if(entry MATCHES "^${t}/")
      list(APPEND seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${entry})
    endif()
  endforeach()
  if(seeds)
    add_test(NAME fuzz_seeds_load_${t} COMMAND gaitlab_fuzz_replay --must-load ${t} ${seeds})
    set_tests_properties(fuzz_seeds_load_${t} PROPERTIES TIMEOUT 60)
  endif()
endforeach()

if(GAITLAB_FUZZ)
  # Coverage for what the fuzzers explore: the core (config, URDF and mesh readers), the
  # terrain plugins and the targets. The tests, the other plugins and the command line build
  # without it: they are never fuzzed, and its counters and comparison hooks cost them build
  # and run time in the sanitizer tree.
  foreach(target gaitlab_core gaitlab_fuzz_target_lib ${GAITLAB_FUZZ_PLUGINS})
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  endforeach()
  add_custom_target(gaitlab_fuzz_targets)
  foreach(t ${GAITLAB_FUZZ_TARGET_NAMES})
    add_executable(gaitlab_fuzz_${t} fuzz_main.cpp)
    target_compile_definitions(gaitlab_fuzz_${t} PRIVATE GAITLAB_FUZZ_TARGET=${t})
    target_link_libraries(gaitlab_fuzz_${t} PRIVATE gaitlab_fuzz_target_lib)
    target_link_options(gaitlab_fuzz_${t} PRIVATE -fsanitize=fuzzer)
    add_dependencies(gaitlab_fuzz_targets gaitlab_fuzz_${t})
  endforeach()
  add_dependencies(gaitlab_fuzz_targets gaitlab_fuzz_replay ${GAITLAB_FUZZ_PLUGINS})
endif()
