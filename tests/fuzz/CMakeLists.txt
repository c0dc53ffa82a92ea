# libFuzzer targets (clang only): configure a separate build with
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -DTILELAB_FUZZ=ON -DTILELAB_WINDOWED=OFF
# and run e.g. build-fuzz/tests/fuzz/fuzz_gltf -max_total_time=60 tests/fuzz/corpus/gltf
# (scripts/fuzz.sh does both, CI runs it for 60 s a target).
if(NOT TILELAB_FUZZ)
  return()
endif()
foreach(t gltf settings)
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
target_link_libraries(fuzz_gltf PRIVATE tilelab_scene)
target_link_libraries(fuzz_settings PRIVATE tilelab_settings)
