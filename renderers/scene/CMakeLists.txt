# tilelab_scene: GL-free scene data (procedural atrium/landscape, glTF loading, light sets).
add_library(tilelab_scene STATIC
  SceneData.cpp
  MeshBuilder.cpp
  ProceduralTextures.cpp
  AtriumScene.cpp
  LandscapeScene.cpp
  ProceduralScenes.cpp
  GltfLoader.cpp
  GltfConvert.cpp
  LightGenerator.cpp)
target_include_directories(tilelab_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tilelab_scene
  PUBLIC glm::glm tilelab_util
  PRIVATE TinyGLTF::TinyGLTF PkgConfig::STB)
# Seeded content must be bit-identical everywhere: no fused multiply-adds behind our back.
target_compile_options(tilelab_scene PRIVATE -ffp-contract=off)
