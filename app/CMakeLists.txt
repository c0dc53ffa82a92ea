# Settings (+ field table): GL-free, used by renderers, UI and app alike.
add_library(tilelab_settings STATIC Settings.cpp)
target_include_directories(tilelab_settings PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tilelab_settings PUBLIC nlohmann_json::nlohmann_json)

# The lab core: frame loop, CLI, exporters, headless run.
add_library(tilelab_app STATIC Lab.cpp Cli.cpp Exporters.cpp RunHeadless.cpp Sweep.cpp Autotune.cpp)
# Lab.cpp computes each light's gpu::tl_lightPower, which the shaders compute too (precise): no
# FMA contraction, or the CPU and GPU importance rankings differ on FMA targets.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(Lab.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
endif()
# The "build" column of sweep results: git describe of the source tree at build time (not
# configure time), else the version; the header is rewritten only when the id changes.
find_package(Git QUIET)
set(TILELAB_BUILD_ID_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/tilelab_build_id.h)
add_custom_target(tilelab_build_id
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${TILELAB_BUILD_ID_HEADER}
          -DVERSION=${PROJECT_VERSION} "-DGIT=${GIT_EXECUTABLE}" -P ${PROJECT_SOURCE_DIR}/cmake/BuildId.cmake
  BYPRODUCTS ${TILELAB_BUILD_ID_HEADER}
  COMMENT "build id (git describe)" VERBATIM)
add_dependencies(tilelab_app tilelab_build_id)
target_include_directories(tilelab_app PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_include_directories(tilelab_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tilelab_app PUBLIC tilelab_renderers tilelab_settings CLI11::CLI11 PkgConfig::STB)

add_executable(tilelab-headless main.cpp)
target_link_libraries(tilelab-headless PRIVATE tilelab_app)

if(TILELAB_WINDOWED)
  set(IMGUI_BACKENDS /usr/share/doc/libimgui-dev/examples/backends)
  add_executable(tilelab main.cpp RunWindowed.cpp Window.cpp
                 ${IMGUI_BACKENDS}/imgui_impl_glfw.cpp ${IMGUI_BACKENDS}/imgui_impl_opengl3.cpp)
  target_compile_definitions(tilelab PRIVATE TILELAB_HAS_WINDOW=1)
  target_include_directories(tilelab PRIVATE /usr/include/imgui/backends)
  set_source_files_properties(${IMGUI_BACKENDS}/imgui_impl_glfw.cpp ${IMGUI_BACKENDS}/imgui_impl_opengl3.cpp
                              PROPERTIES COMPILE_OPTIONS "-w")
  target_link_libraries(tilelab PRIVATE tilelab_app tilelab_ui PkgConfig::GLFW PkgConfig::IMGUI)
  install(TARGETS tilelab tilelab-headless RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
else()
  install(TARGETS tilelab-headless RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
