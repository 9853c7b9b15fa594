# augur_lab: the virtual lab's measurements on a settled bed (bulk density by strike-off,
# the angle of repose fitted all around); `augur lab` (app/lab.cpp) runs the tests.
add_library(augur_lab measure.cpp)
target_include_directories(augur_lab PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(augur_lab PUBLIC augur_dem PRIVATE augur_options)
