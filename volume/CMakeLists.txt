# Volumes (paper, 4.1): NRRD and raw readers and the NRRD writer, implicit shapes, marching cubes, and
# curvature from the volume's derivatives (basin/volume.hpp). On the core, and on io for atomic file writes.
file(GLOB BASIN_VOLUME_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
basin_add_library(volume
  SOURCES ${BASIN_VOLUME_SOURCES}
  INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE $<BUILD_INTERFACE:basin_internal>
  BASIN_PUBLIC core
  BASIN_PRIVATE io)
