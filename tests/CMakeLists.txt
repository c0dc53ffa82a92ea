find_package(GTest REQUIRED)
include(GoogleTest)
# Real third-party models live outside the repository; tests skip when absent.
set(TILELAB_SHARED_ASSETS "${CMAKE_SOURCE_DIR}/../shared/assets")
foreach(area binning scene gl app bench fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
