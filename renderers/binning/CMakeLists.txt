# tilelab_binning: GL-free tile grid, light screen bounds and the CPU binner.
# Unit tested without a GPU (tests/binning); benchmarked in tests/bench/bench_binning.cpp.
add_library(tilelab_binning STATIC
  TileGrid.cpp
  ScreenBounds.cpp
  CpuBinner.cpp
)
target_include_directories(tilelab_binning PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_CURRENT_SOURCE_DIR}/../../shaders/shared
)
target_link_libraries(tilelab_binning PUBLIC glm::glm Threads::Threads)
