# augur_dem: particles, contact laws, neighbour search, walls, insertion, time stepping.
add_library(augur_dem
  particles.cpp
  trimesh.cpp
  walls.cpp
  lists.cpp
  insertion.cpp
  simulation.cpp
  isa.cpp
  contact/registry.cpp
  contact/kernels_avx512.cpp
  contact/kernels_avx2.cpp
  contact/kernels_baseline.cpp
  contact/kernels_avx512_tally.cpp
  contact/kernels_avx2_tally.cpp
  contact/kernels_baseline_tally.cpp
  team.cpp)
target_include_directories(augur_dem PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(augur_dem PUBLIC OpenMP::OpenMP_CXX PRIVATE augur_options PkgConfig::ASSIMP)
# the contact kernels (compiled in kernels_<path>.cpp) may evaluate both sides of a
# select, so that their loops vectorise; no floating-point traps are used
# anywhere, values and rounding are unchanged (this is not -ffast-math)
set_source_files_properties(contact/kernels_avx512.cpp contact/kernels_avx2.cpp contact/kernels_baseline.cpp
                            contact/kernels_avx512_tally.cpp contact/kernels_avx2_tally.cpp contact/kernels_baseline_tally.cpp
                            PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
