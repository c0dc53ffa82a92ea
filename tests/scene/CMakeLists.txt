add_executable(scene_tests
  ProceduralScenesTest.cpp
  LightGeneratorTest.cpp
  GltfLoaderTest.cpp
  GltfErrorsTest.cpp)
target_link_libraries(scene_tests PRIVATE tilelab_scene GTest::gtest_main)
target_compile_definitions(scene_tests PRIVATE TILELAB_SHARED_ASSETS="${TILELAB_SHARED_ASSETS}")
gtest_discover_tests(scene_tests DISCOVERY_TIMEOUT 60)
