# Google Benchmark programs. Run them from a Release build (tools/build release).
add_executable(gaitlab_kernel_bench kernel_bench.cpp)
target_link_libraries(gaitlab_kernel_bench PRIVATE gaitlab_core gaitlab_testing benchmark::benchmark
  gaitlab_warnings)

# Physics backends' speed, all three in one run, with their ratios, and the rough walk through
# the whole pipeline beside bare MuJoCo.
if(GAITLAB_WITH_ODE AND GAITLAB_WITH_BULLET AND GAITLAB_WITH_MUJOCO)
  find_package(mujoco 2.2 REQUIRED)
  add_executable(gaitlab_physics_bench physics_bench.cpp)
  target_link_libraries(gaitlab_physics_bench PRIVATE gaitlab_core gaitlab_testing
    mujoco::mujoco nlohmann_json::nlohmann_json gaitlab_warnings)
  target_compile_definitions(gaitlab_physics_bench PRIVATE
    GAITLAB_BUILD_PLUGIN_DIR="${GAITLAB_BUILD_PLUGIN_DIR}" GAITLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(gaitlab_physics_bench gaitlab_physics_ode gaitlab_physics_bullet
    gaitlab_physics_mujoco gaitlab_terrain_rough gaitlab_gait_ripple
    gaitlab_controller_joint_servo)
endif()

# Terrain building beside PCL's VoxelGrid and OctoMap's reader (their headers stay here).
if(GAITLAB_WITH_PCL AND GAITLAB_WITH_OCTOMAP)
  find_package(MPI COMPONENTS C)
  find_package(PCL 1.12 REQUIRED COMPONENTS common filters)
  find_package(octomap REQUIRED)
  add_executable(gaitlab_terrain_bench terrain_bench.cpp)
  target_include_directories(gaitlab_terrain_bench SYSTEM PRIVATE ${PCL_INCLUDE_DIRS}
    ${OCTOMAP_INCLUDE_DIRS})
  target_link_libraries(gaitlab_terrain_bench PRIVATE gaitlab_core gaitlab_testing
    benchmark::benchmark ${PCL_LIBRARIES} ${OCTOMAP_LIBRARIES} gaitlab_warnings)
  # The same Eigen/PCL allocation agreement as the point-cloud plugin (plugins/CMakeLists.txt).
  target_compile_definitions(gaitlab_terrain_bench PRIVATE EIGEN_MALLOC_ALREADY_ALIGNED=1
    GAITLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GAITLAB_BUILD_PLUGIN_DIR="${GAITLAB_BUILD_PLUGIN_DIR}")
  add_dependencies(gaitlab_terrain_bench gaitlab_terrain_octomap)
endif()

# The whole pipeline profiled stage by stage on each backend, and the recording's rate.
if(GAITLAB_WITH_ODE AND GAITLAB_WITH_BULLET AND GAITLAB_WITH_MUJOCO)
  add_executable(gaitlab_pipeline_bench pipeline_bench.cpp)
  target_link_libraries(gaitlab_pipeline_bench PRIVATE gaitlab_core gaitlab_warnings)
  target_compile_definitions(gaitlab_pipeline_bench PRIVATE GAITLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    GAITLAB_CLI="$<TARGET_FILE:gaitlab>")
  add_dependencies(gaitlab_pipeline_bench gaitlab gaitlab_terrain_flat gaitlab_physics_ode gaitlab_physics_bullet
    gaitlab_physics_mujoco gaitlab_terrain_rough gaitlab_gait_ripple
    gaitlab_controller_joint_servo gaitlab_analyser_trajectory gaitlab_analyser_slip
    gaitlab_analyser_attitude gaitlab_analyser_stability gaitlab_analyser_tracking
    gaitlab_analyser_reaction_torques)
endif()
