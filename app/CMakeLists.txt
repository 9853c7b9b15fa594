# augur_app: scenario loading, checkpoints and the run loop; `augur` is the CLI on top.
add_library(augur_app scenario.cpp strict_yaml.cpp health.cpp checkpoint.cpp runner.cpp summary.cpp sweep.cpp transient.cpp size.cpp estimates.cpp sensors.cpp)
target_include_directories(augur_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(augur_app PUBLIC augur_dem augur_io augur_machine augur_coupling augur_geometry yaml-cpp PRIVATE augur_options)
# the sweep finds scripts/plot_sweep.py in the source tree when not run from it
target_compile_definitions(augur_app PRIVATE AUGUR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(augur main.cpp)
target_compile_definitions(augur PRIVATE AUGUR_VERSION="${PROJECT_VERSION}")
target_link_libraries(augur PRIVATE augur_app augur_bench augur_geometry augur_options)
