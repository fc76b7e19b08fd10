# The C API (include/basin.h), implemented over the C++ libraries. The C++ libraries are private to it: a C
# program sees only basin.h, and the shared library exports only the basin_* functions (hidden visibility).
basin_add_library(c
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/basin_c.cpp
  INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/include
  BASIN_PRIVATE decimate seg
  C_INTERFACE)
target_compile_definitions(basin_c_objects PRIVATE
  BASIN_PROJECT_VERSION_MAJOR=${PROJECT_VERSION_MAJOR}
  BASIN_PROJECT_VERSION_MINOR=${PROJECT_VERSION_MINOR}
  BASIN_PROJECT_VERSION_PATCH=${PROJECT_VERSION_PATCH})
target_link_options(basin_c_shared PRIVATE -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/basin_c.map)
set_target_properties(basin_c_shared PROPERTIES LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/basin_c.map)
