# augur_io: run output (HDF5 snapshots and series, CSV, XDMF sidecar, JSON summary).
add_library(augur_io run_output.cpp)
target_include_directories(augur_io PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(augur_io PRIVATE AUGUR_VERSION="${PROJECT_VERSION}")
# HDF5 is public so that tests and tools can read the files back.
if(TARGET hdf5::hdf5)
  target_link_libraries(augur_io PUBLIC hdf5::hdf5)
else()
  target_include_directories(augur_io SYSTEM PUBLIC ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
  target_compile_definitions(augur_io PUBLIC ${HDF5_C_DEFINITIONS} ${HDF5_DEFINITIONS})
  target_link_libraries(augur_io PUBLIC ${HDF5_C_LIBRARIES})
endif()
target_link_libraries(augur_io PUBLIC augur_dem PRIVATE augur_options)
