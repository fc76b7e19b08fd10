# A project outside basin that uses the installed package, as a pipeline would:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/where/basin/is/installed
# The install test (tests/install/install_test.cmake) copies this folder out of the source tree and builds it.
cmake_minimum_required(VERSION 3.16)
project(basin_consumer LANGUAGES C CXX)

# basinConfigVersion.cmake must turn down a version this package is not (before 1.0, another minor is another API).
find_package(basin 0.1 CONFIG QUIET)
if(basin_FOUND)
  message(FATAL_ERROR "find_package(basin 0.1) accepted basin ${basin_VERSION}")
endif()
find_package(basin 0.3 CONFIG REQUIRED)
message(STATUS "basin ${basin_VERSION} from ${basin_DIR}")

# The C++ program, compiled once, linked against the shared libraries (basin::seg, which brings io and volume as
# it did before the split, and basin::decimate) and again against the static ones by name (segmentation, io for
# the shape generator, decimation), whose OpenMP and Eigen dependencies come through basinConfig.cmake.
add_library(consumer_main OBJECT consumer.cpp)
target_link_libraries(consumer_main PRIVATE basin::seg basin::decimate)
add_executable(consumer $<TARGET_OBJECTS:consumer_main>)
target_link_libraries(consumer PRIVATE basin::seg basin::decimate)
add_executable(consumer_static $<TARGET_OBJECTS:consumer_main>)
target_link_libraries(consumer_static PRIVATE basin::decimate_static basin::seg_static basin::io_static)

# The decimator alone, without the segmentation, io or volume libraries: basin::decimate brings the core.
add_executable(consumer_decimate consumer_decimate.cpp)
target_link_libraries(consumer_decimate PRIVATE basin::decimate)

# The C program, over basin.h only.
add_executable(consumer_c consumer_c.c)
target_link_libraries(consumer_c PRIVATE basin::c)
set_target_properties(consumer_c PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
