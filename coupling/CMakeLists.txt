# augur_coupling: DEM moving walls <-> drive-train multibody.
add_library(augur_coupling dem_shaft_exchange.cpp)
target_include_directories(augur_coupling PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(augur_coupling PUBLIC augur_dem augur_machine PRIVATE augur_options)
