add_executable(augur main.cpp)
target_link_libraries(augur PRIVATE augur_dem augur_options)
