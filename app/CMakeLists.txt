# Settings (+ field table): GL-free, used by renderers, UI and app alike.
add_library(tilelab_settings STATIC Settings.cpp)
target_include_directories(tilelab_settings PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tilelab_settings PUBLIC nlohmann_json::nlohmann_json)

# The lab core: frame loop, CLI, exporters, headless run.
add_library(tilelab_app STATIC Lab.cpp Cli.cpp Exporters.cpp RunHeadless.cpp Sweep.cpp Autotune.cpp)
# The "build" column of sweep results: git describe at configure time, else the version.
set(TILELAB_BUILD_ID "${PROJECT_VERSION}")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --tags --dirty
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE _tl_describe
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE _tl_git_rc)
  if(_tl_git_rc EQUAL 0 AND _tl_describe)
    set(TILELAB_BUILD_ID "${PROJECT_VERSION}+${_tl_describe}")
  endif()
endif()
set_property(SOURCE Sweep.cpp APPEND PROPERTY COMPILE_DEFINITIONS "TILELAB_BUILD_ID=\"${TILELAB_BUILD_ID}\"")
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
