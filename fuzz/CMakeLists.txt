# libFuzzer targets (clang only): cmake --preset fuzz && cmake --build --preset fuzz
add_executable(fuzz_scenario fuzz_scenario.cpp)
target_link_libraries(fuzz_scenario PRIVATE augur_app augur_options)
target_link_options(fuzz_scenario PRIVATE -fsanitize=fuzzer,address,undefined)
