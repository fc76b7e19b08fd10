# Where meshes come from and go to: the OBJ, OFF, PLY, STL and glTF readers and writers, label files, vertex
# welding, and the built-in shape generators (basin/io.hpp, basin/shapes.hpp). Depends on the core alone.
# tinygltf is header-only (Debian libtinygltf-dev) and compiled in here under a namespace of its own.
file(GLOB BASIN_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
basin_add_library(io
  SOURCES ${BASIN_IO_SOURCES}
  INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE Eigen3::Eigen $<BUILD_INTERFACE:basin_internal>
  BASIN_PUBLIC core)
