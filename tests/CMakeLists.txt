include(GoogleTest)
add_subdirectory(plugin_fixtures)

# Test programs are gtest macros, fixtures and set-up; what they test is in the libraries and
# modules, built at the build type's optimisation. At -O1 they compile in 15-27 % less CPU
# time than at -O3 (analyser_test.cpp 22.0 -> 18.8 s, cli_test.cpp 28.3 -> 20.6 s), and CI
# builds every one of them. (-O0 saves more to compile, but leaves the tests' own Eigen
# arithmetic unoptimised.)
# Each test program also knows which optional plugins are built (GAITLAB_WITH_* as 0 or 1),
# so a test that runs one is skipped, not failed, where it is OFF (tests/core/test_util.hpp).
function(gaitlab_test_program target)
  target_compile_options(${target} PRIVATE $<$<CONFIG:Release>:-O1>)
  foreach(option GAITLAB_WITH_ODE GAITLAB_WITH_BULLET GAITLAB_WITH_MUJOCO GAITLAB_WITH_PCL
                 GAITLAB_WITH_OCTOMAP)
    target_compile_definitions(${target} PRIVATE ${option}=$<BOOL:${${option}}>)
  endforeach()
  # The Python package (and so `python:` plugins): not in a sanitizer build.
  if(GAITLAB_WITH_PYTHON AND NOT GAITLAB_SANITIZE)
    target_compile_definitions(${target} PRIVATE GAITLAB_HAS_PYTHON=1)
  else()
    target_compile_definitions(${target} PRIVATE GAITLAB_HAS_PYTHON=0)
  endif()
endfunction()

# Core unit tests: one binary, run test by test so ctest spreads them over both cores.
file(GLOB GAITLAB_CORE_TESTS CONFIGURE_DEPENDS core/*.cpp)
add_executable(gaitlab_core_tests ${GAITLAB_CORE_TESTS})
gaitlab_test_program(gaitlab_core_tests)
target_link_libraries(gaitlab_core_tests PRIVATE gaitlab_core gaitlab_testing GTest::gtest GTest::gtest_main
  nlohmann_json::nlohmann_json
  gaitlab_warnings)
target_compile_definitions(gaitlab_core_tests PRIVATE
  GAITLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GAITLAB_FIXTURE_DIR="${GAITLAB_FIXTURE_DIR}"
  GAITLAB_BUILD_PLUGIN_DIR="${GAITLAB_BUILD_PLUGIN_DIR}"
  GAITLAB_CLI="$<TARGET_FILE:gaitlab>")
add_dependencies(gaitlab_core_tests gaitlab_test_fixtures gaitlab
  gaitlab_gait_wave gaitlab_gait_ripple gaitlab_gait_tripod gaitlab_terrain_flat)
gtest_discover_tests(gaitlab_core_tests DISCOVERY_TIMEOUT 60)

# A plugin's own tests live beside it, in plugins/NAME/test/; each plugin gets one test
# program, gaitlab_NAME_tests, with the core tests' helpers (tests/core/test_util.hpp).
function(gaitlab_plugin_tests name plugin_target)
  file(GLOB sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/plugins/${name}/test/*.cpp)
  add_executable(gaitlab_${name}_tests ${sources})
  gaitlab_test_program(gaitlab_${name}_tests)
  target_include_directories(gaitlab_${name}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/core)
  target_link_libraries(gaitlab_${name}_tests PRIVATE gaitlab_core gaitlab_testing GTest::gtest
    GTest::gtest_main gaitlab_warnings ${ARGN})
  target_compile_definitions(gaitlab_${name}_tests PRIVATE
    GAITLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    GAITLAB_BUILD_PLUGIN_DIR="${GAITLAB_BUILD_PLUGIN_DIR}"
    GAITLAB_CLI="$<TARGET_FILE:gaitlab>")
  add_dependencies(gaitlab_${name}_tests ${plugin_target} gaitlab)
  gtest_discover_tests(gaitlab_${name}_tests DISCOVERY_TIMEOUT 60)
endfunction()
if(GAITLAB_WITH_PCL)
  gaitlab_plugin_tests(terrain_pointcloud gaitlab_terrain_pointcloud)
endif()
if(GAITLAB_WITH_MUJOCO)
  find_package(mujoco 2.2 REQUIRED)  # its tests read the exported model with MuJoCo itself
  gaitlab_plugin_tests(physics_mujoco gaitlab_physics_mujoco mujoco::mujoco)
endif()
if(GAITLAB_WITH_OCTOMAP)
  # The OctoMap terrain's tests write their maps with OctoMap itself.
  find_package(octomap REQUIRED)
  gaitlab_plugin_tests(terrain_octomap gaitlab_terrain_octomap ${OCTOMAP_LIBRARIES})
  target_include_directories(gaitlab_terrain_octomap_tests SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
endif()
# GCC 12 flags malloc/free inside replaced operator new/delete as mismatched: they are not.
set_source_files_properties(core/alloc_counter.cpp PROPERTIES COMPILE_OPTIONS -Wno-mismatched-new-delete)

# Packaging: install, build tests/external_plugin against the install, run its tests and its
# plugin. Not under the sanitizers: it checks the package, and an ASan-built core cannot be
# loaded by an uninstrumented downstream program.
# Its walk runs on ODE.
if(GAITLAB_WITH_ODE)
  add_test(NAME downstream_external_plugin
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/external_plugin/downstream_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(downstream_external_plugin PROPERTIES LABELS no_asan TIMEOUT 600)
endif()

# The physics conformance suite: a program, installed, run here against every backend.
add_executable(gaitlab-conformance conformance/conformance.cpp)
gaitlab_test_program(gaitlab-conformance)
target_link_libraries(gaitlab-conformance PRIVATE gaitlab_testing gaitlab_core gaitlab_warnings)
install(TARGETS gaitlab-conformance RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set_target_properties(gaitlab-conformance PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
set(backends)
foreach(backend ode bullet mujoco)
  string(TOUPPER ${backend} option)
  if(GAITLAB_WITH_${option})
    list(APPEND backends ${backend})
  endif()
endforeach()
# MuJoCo fails one test at the suite's tolerance, a known failure kept in view rather than
# widened (docs/physics.md, "MuJoCo"): 2 degrees below atan(mu) its soft contacts let the
# hexapod move 3.0 mm in the second (2.4 mm settling, then 0.8 mm/s of creep) where the suite
# allows 2 mm. conformance_mujoco runs everything else; conformance_mujoco_known_failure runs
# that test and passes only while it fails that way, so the day MuJoCo holds it shows.
set(GAITLAB_MUJOCO_KNOWN_FAILURE Conformance.FrictionHoldsBelowItsAngleAndSlidesAbove)
# Under the sanitizers the two cases that repeat one short simulation many times (a leg's
# swing against a 30,000-step reference, 100 drops on a heightfield: 88 of the suite's 125 s
# there) are left to the Release run: their code runs in the other cases too, and its
# thousandth repetition shows no memory error the first did not.
set(GAITLAB_CONFORMANCE_EXCLUDED)
if(GAITLAB_SANITIZE)
  set(GAITLAB_CONFORMANCE_EXCLUDED
    Conformance.UnactuatedLegSwingsLikeTheCoreModel:Conformance.FeetRestOnTheHeightfieldWhereverTheyLand)
endif()
foreach(backend ${backends})
  set(excluded ${GAITLAB_CONFORMANCE_EXCLUDED})
  if(backend STREQUAL mujoco)
    list(APPEND excluded ${GAITLAB_MUJOCO_KNOWN_FAILURE})
  endif()
  set(filter)
  if(excluded)
    list(JOIN excluded ":" excluded)
    set(filter --gtest_filter=-${excluded})
  endif()
  add_test(NAME conformance_${backend}
    COMMAND gaitlab-conformance $<TARGET_FILE:gaitlab_physics_${backend}> ${filter})
  set_tests_properties(conformance_${backend} PROPERTIES TIMEOUT 900)
endforeach()
if(GAITLAB_WITH_MUJOCO)
  add_test(NAME conformance_mujoco_known_failure
    COMMAND gaitlab-conformance $<TARGET_FILE:gaitlab_physics_mujoco>
      --gtest_filter=${GAITLAB_MUJOCO_KNOWN_FAILURE})
  set_tests_properties(conformance_mujoco_known_failure PROPERTIES TIMEOUT 300
    PASS_REGULAR_EXPRESSION "slid on a slope 2 degrees below atan\\(mu\\)"
    FAIL_REGULAR_EXPRESSION "above atan")
endif()
add_subdirectory(fuzz)

# The Python package's tests (pytest, tests/python), on the build tree's package and CLI.
# kernel_values prints the C++ kernels for them to compare the bindings with.
if(TARGET gaitlab_python)
  add_executable(gaitlab_kernel_values python/kernel_values.cpp)
  gaitlab_test_program(gaitlab_kernel_values)
  target_link_libraries(gaitlab_kernel_values PRIVATE gaitlab_core nlohmann_json::nlohmann_json
    gaitlab_warnings)
  add_test(NAME python_tests
    COMMAND ${GAITLAB_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_tests PROPERTIES LABELS no_asan TIMEOUT 600 COST 900
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;GAITLAB_CLI=$<TARGET_FILE:gaitlab>;GAITLAB_KERNEL_VALUES=$<TARGET_FILE:gaitlab_kernel_values>;GAITLAB_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  add_dependencies(gaitlab_kernel_values gaitlab_python gaitlab)
endif()

# Studies through a real single-node Slurm (tests/slurm: munged, slurmctld and slurmd from
# Debian's slurm-wlm and munge, started by the test on a private configuration): the quick
# study, so ODE and Bullet. Not under the sanitizers: it checks the executor, not memory.
if(NOT GAITLAB_SANITIZE AND GAITLAB_WITH_ODE AND GAITLAB_WITH_BULLET)
  if(NOT DEFINED GAITLAB_PYTHON)
    set(GAITLAB_PYTHON /usr/bin/python3)
  endif()
  add_test(NAME slurm_study
    COMMAND ${GAITLAB_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/slurm)
  set_tests_properties(slurm_study PROPERTIES LABELS no_asan TIMEOUT 900 COST 900
    ENVIRONMENT "GAITLAB_CLI=$<TARGET_FILE:gaitlab>;GAITLAB_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()

# The sample robots and the import tests' files are what tools/make_sample_robots.py writes:
# a change to the script (or to the zoo's, which gives the octopod) is a change to them.
if(NOT DEFINED GAITLAB_PYTHON)
  set(GAITLAB_PYTHON /usr/bin/python3)
endif()
add_test(NAME sample_robots_are_generated
  COMMAND ${GAITLAB_PYTHON} ${PROJECT_SOURCE_DIR}/tools/make_sample_robots.py --check)

# The robot zoo (tools/make_zoo_robots.py): 20 legged robots gaitlab has never seen, from
# the URDF alone, each stands 3 s and walks 1 m, on flat and on rough ground in ODE and
# MuJoCo, with its derived stance, servo gains and gait timing (tools/zoo_walk.py); more
# robots are the zoo bench (docs/robots.md). Not under the sanitizers: it checks the
# derivation, not memory.
if(NOT GAITLAB_SANITIZE AND GAITLAB_WITH_ODE AND GAITLAB_WITH_MUJOCO)
  add_test(NAME robot_zoo_stands
    COMMAND ${GAITLAB_PYTHON} ${PROJECT_SOURCE_DIR}/tools/zoo_walk.py --stand --count 20
            --require-all --gaitlab $<TARGET_FILE:gaitlab>)
  set_tests_properties(robot_zoo_stands PROPERTIES LABELS no_asan TIMEOUT 600 COST 300)
  # Every robot of the same 20 walks 1 m, flat and rough, in ODE and MuJoCo, on its defaults.
  add_test(NAME robot_zoo_walks
    COMMAND ${GAITLAB_PYTHON} ${PROJECT_SOURCE_DIR}/tools/zoo_walk.py --count 20
            --require-all --gaitlab $<TARGET_FILE:gaitlab>)
  set_tests_properties(robot_zoo_walks PROPERTIES LABELS no_asan TIMEOUT 900 COST 400)
  # The quadrupeds crawl too (gait.wave on four legs: the body swayed into each next
  # triangle of feet, within the stance legs' joints): 1 m within 120 s. Seed 2's 40 robots,
  # whose small and weak-kneed quadrupeds (0.57-2.5 kg) are the crawl's hard cases.
  add_test(NAME robot_zoo_crawls
    COMMAND ${GAITLAB_PYTHON} ${PROJECT_SOURCE_DIR}/tools/zoo_walk.py --seed 2 --count 40
            --duration 120 --quadruped-gait gait.wave --require-all
            --gaitlab $<TARGET_FILE:gaitlab>)
  set_tests_properties(robot_zoo_crawls PROPERTIES LABELS no_asan TIMEOUT 1200 COST 600)
endif()

# The walking outcomes on full-length runs: not under the sanitizers (a minute of simulated
# walking per case is ten there), so not built there either;
# tests/core/walking_smoke_test.cpp walks a short way in every build.
# They walk on the three engines, so they are built only with all three.
if(GAITLAB_SANITIZE OR NOT (GAITLAB_WITH_ODE AND GAITLAB_WITH_BULLET AND GAITLAB_WITH_MUJOCO))
  return()
endif()
add_executable(gaitlab_walking_tests walking/walking_test.cpp)
gaitlab_test_program(gaitlab_walking_tests)
target_link_libraries(gaitlab_walking_tests PRIVATE gaitlab_core GTest::gtest GTest::gtest_main
  nlohmann_json::nlohmann_json gaitlab_warnings)
# (GAITLAB_CLI for tests/core/test_util.hpp, whose CSV and file helpers the walks use.)
target_compile_definitions(gaitlab_walking_tests PRIVATE GAITLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GAITLAB_CLI="$<TARGET_FILE:gaitlab>")
# COST: on a fresh clone ctest has no timings yet and would start these, the longest tests
# (one to three minutes each), last, leaving one core idle at the end; the rough walks first,
# then the other walks, then everything else.
gtest_discover_tests(gaitlab_walking_tests DISCOVERY_TIMEOUT 60
  TEST_FILTER "WaveAndRipple/*:GaitSpeed.*"
  PROPERTIES LABELS no_asan TIMEOUT 600 COST 2000)
gtest_discover_tests(gaitlab_walking_tests DISCOVERY_TIMEOUT 60
  TEST_FILTER "-WaveAndRipple/*:GaitSpeed.*"
  PROPERTIES LABELS no_asan TIMEOUT 600 COST 1000)

# The replay page in headless Chromium (replay/test), registered always: without the npm
# packages tools/setup installs (the player's bundle, playwright-core) it fails saying so.
add_test(NAME replay_browser
  COMMAND ${PROJECT_SOURCE_DIR}/replay/test/run_browser_test.sh $<TARGET_FILE:gaitlab>
    ${CMAKE_BINARY_DIR}/replay_browser_test)
set_tests_properties(replay_browser PROPERTIES LABELS no_asan TIMEOUT 600)
