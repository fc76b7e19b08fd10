# The core every library uses: the one mesh type and its array conversions (basin/mesh.hpp), the typed errors
# (basin/error.hpp), and, private to the libraries, the memory and thread helpers under internal/.
basin_add_library(core
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/mesh.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/memory.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/src/attributes.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/bvh.cpp
  INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/include
  PUBLIC OpenMeshCore
  PRIVATE $<BUILD_INTERFACE:basin_internal>
  DEFINITIONS _USE_MATH_DEFINES)

# Headers the libraries share but users never see (huge-page arrays, OpenMP thread index, byte order, the
# closest-point hierarchy): an include path for the build tree only, linked privately and never installed or
# exported.
add_library(basin_internal INTERFACE)
target_include_directories(basin_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/internal)
