add_library(tilelab_gl STATIC GlContext.cpp GlUtil.cpp ShaderLoader.cpp Program.cpp)
target_include_directories(tilelab_gl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${TILELAB_SOURCE_ROOT}/shaders/shared)
target_compile_definitions(tilelab_gl PRIVATE TILELAB_SOURCE_SHADER_DIR="${TILELAB_SOURCE_ROOT}/shaders")
target_link_libraries(tilelab_gl PUBLIC PkgConfig::EPOXY PkgConfig::EGL tilelab_util glm::glm)
