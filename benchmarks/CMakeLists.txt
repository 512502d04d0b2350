# Google Benchmark programs. Run them from a Release build (tools/build release).
add_executable(gaitlab_kernel_bench kernel_bench.cpp)
target_link_libraries(gaitlab_kernel_bench PRIVATE gaitlab_core gaitlab_testing benchmark::benchmark
  gaitlab_warnings)
