add_executable(gl_tests gl_context_test.cpp gl_shader_test.cpp gl_forward_test.cpp gl_tiled_cpu_test.cpp)
target_sources(gl_tests PRIVATE gl_tiled_gpu_test.cpp)
target_link_libraries(gl_tests PRIVATE tilelab_app GTest::gtest_main)
# GL tests share one context per process; run them serially within the binary.
gtest_discover_tests(gl_tests PROPERTIES ENVIRONMENT "LIBGL_ALWAYS_SOFTWARE=1;GALLIUM_DRIVER=llvmpipe" DISCOVERY_TIMEOUT 60)
