# augur_geometry: parametric screws and housings, mesh writers, CAD import
# (assimp for mesh formats, OpenCASCADE for STEP and IGES), mesh inspection,
# and the `augur mesh` command.
find_package(OpenCASCADE REQUIRED CONFIG)
# Debian's OpenCASCADE targets name /usr/lib/.../libtbb.so, which only the
# optional libtbb-dev provides; the toolkits already load libtbb.so.12 by
# themselves, so drop link entries whose file is missing.
foreach(tk IN LISTS OpenCASCADE_LIBRARIES)
  if(TARGET ${tk})
    get_target_property(deps ${tk} INTERFACE_LINK_LIBRARIES)
    if(deps)
      set(kept)
      foreach(d IN LISTS deps)
        if(IS_ABSOLUTE "${d}" AND NOT EXISTS "${d}")
          continue()
        endif()
        list(APPEND kept "${d}")
      endforeach()
      set_target_properties(${tk} PROPERTIES INTERFACE_LINK_LIBRARIES "${kept}")
    endif()
  endif()
endforeach()
add_library(augur_geometry
  mesh_builder.cpp
  screw.cpp
  housing.cpp
  mesh_io.cpp
  mesh_read.cpp
  cad_occt.cpp
  inspect.cpp
  mesh_command.cpp)
target_include_directories(augur_geometry PUBLIC ${PROJECT_SOURCE_DIR})
# OpenCASCADE headers are third-party: include them as system headers so the
# project warnings stay on for our own code only
target_include_directories(augur_geometry SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(augur_geometry PUBLIC augur_dem PRIVATE augur_options Eigen3::Eigen
  TKSTEP TKIGES TKXSBase TKMesh TKBRep TKTopAlgo TKG3d TKMath TKernel)
# Eigen's AVX-512 packets (x86-64-v4 or -march=native on such a CPU) hit a false
# -Wmaybe-uninitialized in GCC 12's own _mm512_undefined_pd (GCC PR 105593):
# silenced for the one file that uses Eigen's dense products, nowhere else
set_source_files_properties(inspect.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)

# builds assets/screw_sample.step (a swept-flight screw solid) with OpenCASCADE
add_executable(make_step_sample make_step_sample.cpp)
target_include_directories(make_step_sample SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(make_step_sample PRIVATE augur_geometry augur_options
  TKSTEP TKIGES TKXSBase TKBO TKOffset TKPrim TKTopAlgo TKBRep TKGeomAlgo TKG2d TKG3d TKGeomBase TKMath TKernel)
