# augur_machine: the drive train (Bullet multibody, motors, gearbox, protection).
# Bullet (double precision) is private: no Bullet type appears in machine/'s headers.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
file(GLOB AUGUR_MACHINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(augur_machine ${AUGUR_MACHINE_SOURCES})
target_include_directories(augur_machine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(augur_machine PRIVATE PkgConfig::BULLET augur_options)
