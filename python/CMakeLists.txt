# The `augur` Python module (pybind11, Debian's pybind11-dev and python3-dev):
#   PYTHONPATH=build/release/python /usr/bin/python3 -c "import augur"
# Built for Debian's /usr/bin/python3 (numpy, matplotlib from Debian); the python3 on PATH may be another.
if(NOT DEFINED Python_EXECUTABLE)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the augur module is built for")
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(augur_python NO_EXTRAS augur_module.cpp)
set_target_properties(augur_python PROPERTIES OUTPUT_NAME augur LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(augur_python PRIVATE augur_app augur_options)
