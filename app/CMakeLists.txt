# augur_app: scenario loading, the case API, checkpoints and the run loop; `augur` (cli/) is the command line on top.
add_library(augur_app scenario.cpp strict_yaml.cpp health.cpp checkpoint.cpp runner.cpp run_folder.cpp signals.cpp summary.cpp sweep.cpp transient.cpp size.cpp estimates.cpp sensors.cpp lab.cpp calibrate.cpp)
target_include_directories(augur_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(augur_app PUBLIC augur_dem augur_io augur_machine augur_coupling augur_geometry augur_lab yaml-cpp PRIVATE augur_options)
# the sweep finds scripts/plot_sweep.py in the source tree when not run from it
target_compile_definitions(augur_app PRIVATE AUGUR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

