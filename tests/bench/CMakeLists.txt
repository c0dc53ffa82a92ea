# Google Benchmark binaries (TILELAB_BENCHMARKS). Not registered with ctest: run them by hand,
# e.g. ./tests/bench/bench_binning --benchmark_filter='L2000/|L100000/'
if(NOT TILELAB_BENCHMARKS)
  return()
endif()
find_package(benchmark REQUIRED)

add_executable(bench_binning bench_binning.cpp)
target_link_libraries(bench_binning PRIVATE tilelab_binning benchmark::benchmark)
