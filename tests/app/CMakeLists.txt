add_executable(app_tests app_settings_test.cpp app_export_test.cpp app_sweep_test.cpp)
target_link_libraries(app_tests PRIVATE tilelab_app GTest::gtest_main)
gtest_discover_tests(app_tests)

add_test(NAME cli_errors COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:tilelab-headless>)
set_tests_properties(cli_errors PROPERTIES ENVIRONMENT "LIBGL_ALWAYS_SOFTWARE=1;GALLIUM_DRIVER=llvmpipe")

# The issue's acceptance commands, end to end, headless.
add_test(NAME headless_forward_atrium
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/headless_smoke.sh $<TARGET_FILE:tilelab-headless> ${CMAKE_CURRENT_BINARY_DIR}/smoke)
set_tests_properties(headless_forward_atrium PROPERTIES ENVIRONMENT "LIBGL_ALWAYS_SOFTWARE=1;GALLIUM_DRIVER=llvmpipe")

# Sweeps end to end (ci-small grid, invalid files, SIGINT, autotune, report.py).
add_test(NAME sweep_end_to_end
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.sh $<TARGET_FILE:tilelab-headless> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/sweep)
set_tests_properties(sweep_end_to_end PROPERTIES ENVIRONMENT "LIBGL_ALWAYS_SOFTWARE=1;GALLIUM_DRIVER=llvmpipe" TIMEOUT 120)
