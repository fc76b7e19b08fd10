cmake_minimum_required(VERSION 3.20)
project(basin VERSION 0.3.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
include(GNUInstallDirs)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BASIN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BASIN_WERROR "Treat warnings in project code as errors" OFF)
option(BASIN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(BASIN_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(BASIN_BUILD_PYTHON "Build the Python module (pybind11); skipped with a message when pybind11 is missing" ON)
option(BASIN_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (clang; instruments the whole build)" OFF)

find_package(OpenMesh REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# The per-element passes of libseg and libdecimate (and the metrics) run on OpenMP threads where it is found.
find_package(OpenMP)
set(BASIN_HAVE_OPENMP ${OpenMP_CXX_FOUND})
set(BASIN_OPENMP "")
if(OpenMP_CXX_FOUND)
  set(BASIN_OPENMP OpenMP::OpenMP_CXX)
endif()

# Warnings for project code only (targets call basin_warnings()).
function(basin_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
  # OpenMesh's PropertyT<VectorT>::push_back() default-constructs an uninitialised VectorT on purpose; GCC 12
  # reports that inside libstdc++ (not a system header of OpenMesh's), so this one warning is off.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
  endif()
  if(BASIN_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

if(BASIN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(cmake/BasinLibrary.cmake)

if(BASIN_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "BASIN_BUILD_FUZZ needs clang (libFuzzer): configure with CXX=clang++")
  endif()
  # Everything the fuzz targets link is instrumented for coverage and checked by ASan and UBSan; libstdc++'s
  # assertions catch an index past a vector's end even where ASan sees allocated memory.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined -D_GLIBCXX_ASSERTIONS)
  add_link_options(-fsanitize=address,undefined)
endif()

# OpenMesh headers are third-party: include them as system headers so their warnings stay out of ours.
get_target_property(_om_inc OpenMeshCore INTERFACE_INCLUDE_DIRECTORIES)
set_target_properties(OpenMeshCore PROPERTIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${_om_inc}")

# The libraries, in the order of their graph: core at the bottom; io, volume and libseg on it (volume on io for
# its writes); libdecimate on the core alone.
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(volume)
add_subdirectory(libseg)
add_subdirectory(libdecimate)
add_subdirectory(tools)
add_subdirectory(capi)
if(BASIN_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(BASIN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BASIN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(BASIN_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

include(cmake/BasinInstall.cmake)
