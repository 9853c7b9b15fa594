# Default suite: every tests/test_*.cpp is one GoogleTest executable.
# Long validation runs carry the ctest label `validation` (see CMakePresets.json):
# a test whose suite name ends in "Validation" (TEST(FishFeederValidation, ...))
# gets that label instead of `unit`, so `ctest --preset release` leaves it out
# and `ctest --preset validation` runs it.
find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB AUGUR_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${AUGUR_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE augur_dem augur_options GTest::gtest_main)
  foreach(lib augur_io augur_app augur_geometry augur_machine augur_coupling augur_bench)
    if(TARGET ${lib})
      target_link_libraries(${name} PRIVATE ${lib})
    endif()
  endforeach()
  target_compile_definitions(${name} PRIVATE
    AUGUR_REFERENCE_DIR="${PROJECT_SOURCE_DIR}/tests/reference"
    AUGUR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    AUGUR_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-*Validation.*" PROPERTIES LABELS unit
    ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "*Validation.*" PROPERTIES LABELS validation
    TIMEOUT 7200 ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
endforeach()

# the Python module, from Debian's /usr/bin/python3 with the build's python/ folder on PYTHONPATH
if(TARGET augur_python)
  add_test(NAME Python.CaseRunsLikeTheCommandLine COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/python/test_augur.py)
  set_tests_properties(Python.CaseRunsLikeTheCommandLine PROPERTIES LABELS unit TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;AUGUR_SOURCE_DIR=${PROJECT_SOURCE_DIR};AUGUR_EXE=$<TARGET_FILE:augur>")
endif()
