# Google Benchmark programs. Run them from a Release build (tools/build release).
add_executable(gaitlab_kernel_bench kernel_bench.cpp)
target_link_libraries(gaitlab_kernel_bench PRIVATE gaitlab_core gaitlab_testing benchmark::benchmark
  gaitlab_warnings)

# Physics backends' speed, both in one run, with their ratio.
add_executable(gaitlab_physics_bench physics_bench.cpp)
target_link_libraries(gaitlab_physics_bench PRIVATE gaitlab_core gaitlab_testing gaitlab_warnings)
target_compile_definitions(gaitlab_physics_bench PRIVATE GAITLAB_BUILD_PLUGIN_DIR="${GAITLAB_BUILD_PLUGIN_DIR}")
add_dependencies(gaitlab_physics_bench gaitlab_physics_ode gaitlab_physics_bullet)
