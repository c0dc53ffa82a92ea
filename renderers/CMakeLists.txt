add_library(tilelab_util INTERFACE)
target_include_directories(tilelab_util INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/util)

add_subdirectory(binning)
add_subdirectory(scene)
add_subdirectory(gl)

# The renderers: one file pair per renderer, plus the GPU-side scene and lights.
file(GLOB TILELAB_RENDERER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tilelab_renderers STATIC ${TILELAB_RENDERER_SOURCES})
target_include_directories(tilelab_renderers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tilelab_renderers PUBLIC tilelab_gl tilelab_scene tilelab_binning tilelab_util tilelab_settings)
