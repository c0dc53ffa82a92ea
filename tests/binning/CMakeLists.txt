# binning_tests: the GL-free binning core against a brute-force reference (no GPU needed).
add_executable(binning_tests
  test_light_bounds.cpp
  test_cpu_binner.cpp
  test_cluster_binner.cpp
)
target_link_libraries(binning_tests PRIVATE tilelab_binning GTest::gtest_main)
# test_light_bounds.cpp runs SphereSoa.h's lanes against its scalar code: like CpuBinner.cpp it
# needs them to round alike (no FMA contraction, as on targets with FMA).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(test_light_bounds.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
endif()
gtest_discover_tests(binning_tests DISCOVERY_TIMEOUT 60)

# light_bounds.h must also compile as GLSL 4.50. -G: OpenGL SPIR-V, the mode in which
# glslang processes #include (GL_GOOGLE_include_directive).
find_program(GLSLANG_VALIDATOR glslangValidator)
if(GLSLANG_VALIDATOR)
  add_test(NAME binning_glsl_light_bounds
    COMMAND ${GLSLANG_VALIDATOR} -G -I${CMAKE_CURRENT_SOURCE_DIR}/../../shaders/shared
            -o ${CMAKE_CURRENT_BINARY_DIR}/light_bounds_check.spv
            ${CMAKE_CURRENT_SOURCE_DIR}/glsl/light_bounds_check.comp)
else()
  message(STATUS "glslangValidator not found: GLSL check of light_bounds.h skipped")
endif()
