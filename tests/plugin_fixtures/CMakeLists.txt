# Plugin modules for the loader tests, each in a folder of its own so a scan of one folder
# sees exactly one case. None goes into the real plugin folder.
set(GAITLAB_FIXTURE_DIR ${CMAKE_BINARY_DIR}/test_modules PARENT_SCOPE)
set(fixture_dir ${CMAKE_BINARY_DIR}/test_modules)

function(fixture name folder source)
  fixture_of_kind(gait ${name} ${folder} ${source} ${ARGN})
endfunction()

function(fixture_of_kind kind name folder source)
  add_library(fixture_${name} MODULE ${source})
  target_link_libraries(fixture_${name} PRIVATE gaitlab_core)
  target_compile_definitions(fixture_${name} PRIVATE ${ARGN})
  set_target_properties(fixture_${name} PROPERTIES PREFIX "" OUTPUT_NAME gaitlab-${kind}-${name}
    LIBRARY_OUTPUT_DIRECTORY ${fixture_dir}/${folder})
  add_dependencies(gaitlab_test_fixtures fixture_${name})
endfunction()

add_custom_target(gaitlab_test_fixtures)
fixture(good good fixture_gait.cpp)
fixture(noparams noparams fixture_gait.cpp FIXTURE_NO_PARAMS "FIXTURE_TYPE=\"gait.noparams\"")
fixture(dup_a duplicate fixture_gait.cpp)
fixture(dup_b duplicate fixture_gait.cpp)
fixture(noentry noentry fixture_broken.cpp FIXTURE_NO_ENTRY)
fixture(badmagic badmagic fixture_broken.cpp FIXTURE_MAGIC=0x12345678u)
fixture(badabi badabi fixture_broken.cpp FIXTURE_ABI=999u)
fixture(badsize badsize fixture_broken.cpp FIXTURE_SIZE=16u)
fixture(badprefix badprefix fixture_broken.cpp FIXTURE_TYPE="terrain.pretender")
fixture(baddefault baddefault fixture_broken.cpp FIXTURE_BAD_DEFAULT)
fixture(badbuild badbuild fixture_broken.cpp
  "FIXTURE_BUILD_ABI=\"libstdc++ 11 cxx11-abi 1, Eigen 3.3.9 align 32/32\"")
fixture(badmode badmode fixture_broken.cpp FIXTURE_COMMAND_MODE=::gaitlab::CommandMode::Torque)
fixture(unresolved unresolved fixture_broken.cpp FIXTURE_UNRESOLVED)
fixture_of_kind(physics limited limited fixture_limited_physics.cpp)
fixture_of_kind(analyser kitanalyser kit fixture_kit_plugins.cpp)
fixture_of_kind(controller kitcontroller kit fixture_kit_plugins.cpp FIXTURE_CONTROLLER)
# One folder holding a failing plugin of each kind (fixture_throwing.cpp).
fixture_of_kind(physics throwing_physics throwing fixture_throwing.cpp FIXTURE_KIND=1)
fixture_of_kind(gait throwing_gait throwing fixture_throwing.cpp FIXTURE_KIND=3)
fixture_of_kind(controller throwing_controller throwing fixture_throwing.cpp FIXTURE_KIND=4)
fixture_of_kind(analyser throwing_analyser throwing fixture_throwing.cpp FIXTURE_KIND=5)
