# tilelab_binning: GL-free tile grid, light screen bounds and the CPU binner.
# Unit tested without a GPU (tests/binning); benchmarked in tests/bench/bench_binning.cpp.
add_library(tilelab_binning STATIC
  TileGrid.cpp
  ScreenBounds.cpp
  CpuBinner.cpp
  ClusterBinner.cpp
  SphereSoa.h
  ModeChoice.h
)
target_include_directories(tilelab_binning PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_CURRENT_SOURCE_DIR}/../../shaders/shared
)
target_link_libraries(tilelab_binning PUBLIC glm::glm Threads::Threads)
# CpuBinner's scalar (thesis) and 4-lane (fast) sphere bounds must round identically: no FMA
# contraction (matters on targets with FMA, e.g. aarch64 or -march=native builds).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(CpuBinner.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
endif()
