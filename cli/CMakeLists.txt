# augur, the command line: a table of sub-commands over augur_app, augur_bench and augur_geometry.
# The binary stays at build/<preset>/app/augur, where the README and the tests look for it.
add_executable(augur main.cpp)
set_target_properties(augur PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/app)
target_compile_definitions(augur PRIVATE AUGUR_VERSION="${PROJECT_VERSION}")
target_link_libraries(augur PRIVATE augur_app augur_bench augur_geometry augur_options)
