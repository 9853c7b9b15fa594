cmake_minimum_required(VERSION 3.25)
project(augur VERSION 0.1.0 LANGUAGES C CXX)

# Augur: coupled DEM / rigid-body simulator for bulk-material handling machines.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(AUGUR_BUILD_TESTS "Build the GoogleTest suite" ON)
option(AUGUR_BUILD_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
# Off (the default): a portable x86-64 build whose hot kernels are compiled for
# AVX-512, AVX2 and baseline x86-64 and chosen at run time (dem/isa.hpp).
# On: everything compiled for the build machine only (-march=native).
option(AUGUR_NATIVE "Tune for the build machine (-march=native)" OFF)
option(AUGUR_WERROR "Treat warnings as errors" OFF)
option(AUGUR_BUILD_PYTHON "Build the augur Python module (pybind11, /usr/bin/python3)" ON)
# the Python module is a shared object that links the static libraries: they are
# position independent (without interposition, so calls stay direct and inlinable)
if(AUGUR_BUILD_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

find_package(PkgConfig REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
pkg_check_modules(ASSIMP REQUIRED IMPORTED_TARGET assimp)

# project-wide warning and optimisation flags, applied per target
add_library(augur_options INTERFACE)
target_compile_options(augur_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -fno-semantic-interposition
  $<$<BOOL:${AUGUR_WERROR}>:-Werror>
  $<$<CONFIG:Release,RelWithDebInfo>:-O3 -fno-math-errno>
  $<$<BOOL:${AUGUR_NATIVE}>:-march=native>)
# AUGUR_ARCH: the -march of every translation unit (e.g. x86-64-v3 for the CI
# check that an ISA-specific diagnostic is caught); empty: the compiler's default
set(AUGUR_ARCH "" CACHE STRING "-march for every translation unit (empty: compiler default; ignored with AUGUR_NATIVE)")
if(AUGUR_ARCH AND NOT AUGUR_NATIVE)
  target_compile_options(augur_options INTERFACE -march=${AUGUR_ARCH})
endif()
target_compile_definitions(augur_options INTERFACE $<$<BOOL:${AUGUR_NATIVE}>:AUGUR_NATIVE_BUILD>)
# floating point stays strict IEEE (no -ffast-math, and no contraction of a*b+c into
# fused multiply-adds, which GCC does by default for C++): results are bitwise
# reproducible, and the same with or without -march=native.
target_compile_options(augur_options INTERFACE -ffp-contract=off)

add_subdirectory(dem)
add_subdirectory(io)
add_subdirectory(machine)
add_subdirectory(coupling)
add_subdirectory(geometry)
add_subdirectory(lab)
add_subdirectory(bench)
add_subdirectory(app)
add_subdirectory(cli)
if(AUGUR_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(AUGUR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(AUGUR_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
