# Segmentation (Mangan & Whitaker 1999): topology, heights, graphs, watershed, merge, crease merge, parts mode
# and scoring. Depends on the core alone; it reads no files.
file(GLOB BASIN_SEG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# The per-vertex height passes are independent per vertex and run on OpenMP threads; the result does not
# depend on the thread count (tests/threads_test.cpp).
# Eigen is used inside the sources only (no public header includes it).
basin_add_library(seg
  SOURCES ${BASIN_SEG_SOURCES}
  INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE Eigen3::Eigen ${BASIN_OPENMP} $<BUILD_INTERFACE:basin_internal>
  BASIN_PUBLIC core)
