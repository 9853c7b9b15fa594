# augur_bench: benchmarks against the peer codes (LAMMPS), `augur bench ...`.
add_library(augur_bench settle_case.cpp settle.cpp)
target_include_directories(augur_bench PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(augur_bench PUBLIC augur_dem PRIVATE augur_options)

# stand-alone driver: augur-bench settle [options]
add_executable(augur-bench main.cpp)
target_link_libraries(augur-bench PRIVATE augur_bench augur_options)
