# libFuzzer targets (clang only): cmake --preset fuzz && cmake --build --preset fuzz; docs/fuzzing.md
add_executable(fuzz_scenario fuzz_scenario.cpp)
target_link_libraries(fuzz_scenario PRIVATE augur_app augur_options)
target_link_options(fuzz_scenario PRIVATE -fsanitize=fuzzer,address,undefined)

# the mesh readers, one target per format (the format is chosen by the file's extension)
foreach(ext stl obj ply step)
  add_executable(fuzz_${ext} fuzz_mesh.cpp)
  target_compile_definitions(fuzz_${ext} PRIVATE AUGUR_FUZZ_EXT="${ext}")
  target_link_libraries(fuzz_${ext} PRIVATE augur_app augur_options)
  target_link_options(fuzz_${ext} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
