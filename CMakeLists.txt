cmake_minimum_required(VERSION 3.25)
project(tilelab VERSION 0.1.0 LANGUAGES CXX C)

# tilelab: a light-culling lab. One target per folder:
#   renderers/util     header-only helpers (Result)
#   renderers/binning  GL-free tile grid, light screen bounds, CPU binner   -> tilelab_binning
#   renderers/scene    GL-free scenes: procedural atrium/landscape, glTF, lights -> tilelab_scene
#   renderers/gl       thin GL layer: EGL/GL context, shader loader, buffers, timers -> tilelab_gl
#   renderers          the renderers themselves (forward, tiled-cpu, ...)   -> tilelab_renderers
#   ui                 ImGui panels, no GL calls                            -> tilelab_ui
#   app                Settings, CLI, frame loop, exporters, executables    -> tilelab_app, tilelab
#   tests              ctest suites (GL ones run headless on llvmpipe)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

option(TILELAB_WINDOWED "Build the windowed app (GLFW + ImGui)" ON)
option(TILELAB_TESTS "Build the tests" ON)
option(TILELAB_BENCHMARKS "Build the Google Benchmark binaries" ON)
option(TILELAB_FUZZ "Build the libFuzzer targets (clang)" OFF)
option(TILELAB_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)

if(TILELAB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

add_compile_options(-Wall -Wextra -Wno-unused-parameter -Wno-missing-field-initializers)

find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(glm REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
find_package(TinyGLTF REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
if(TILELAB_WINDOWED)
  pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)
  pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
endif()

# Where the binary looks for shaders/ and assets/ when run from the build tree.
set(TILELAB_SOURCE_ROOT "${CMAKE_CURRENT_SOURCE_DIR}")
include(GNUInstallDirs)
set(TILELAB_INSTALL_DATADIR "${CMAKE_INSTALL_DATADIR}/tilelab")

add_subdirectory(renderers)
if(TILELAB_WINDOWED)
  add_subdirectory(ui)
endif()
add_subdirectory(app)

install(DIRECTORY shaders/ DESTINATION ${TILELAB_INSTALL_DATADIR}/shaders)
install(DIRECTORY assets/ DESTINATION ${TILELAB_INSTALL_DATADIR}/assets)

if(TILELAB_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
