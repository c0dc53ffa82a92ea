add_library(tilelab_ui STATIC LabUi.cpp)
target_include_directories(tilelab_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tilelab_ui PUBLIC tilelab_settings PkgConfig::IMGUI)
target_include_directories(tilelab_ui PUBLIC ${TILELAB_SOURCE_ROOT}/renderers)
