# augur_bench: benchmarks against the peer codes (LAMMPS, LIGGGHTS), `augur bench ...`.
add_library(augur_bench common.cpp settle_case.cpp settle.cpp pour_case.cpp pour.cpp screw_case.cpp screw.cpp coupling.cpp threads.cpp two_body.cpp perlite.cpp)
target_compile_definitions(augur_bench PRIVATE AUGUR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(augur_bench PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(augur_bench PUBLIC augur_dem augur_geometry PRIVATE augur_app augur_lab yaml-cpp augur_options)

# stand-alone driver: augur-bench settle|screw [options]
add_executable(augur-bench main.cpp)
target_link_libraries(augur-bench PRIVATE augur_bench augur_options)
