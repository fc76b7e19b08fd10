# Decimation library: consumes integer labels, knows nothing of how they were made. It depends on the core
# alone (the mesh type, errors, the memory helpers); `readelf -d libbasin_decimate.so` names no other basin
# library (tests/install/install_test.cmake checks it).
file(GLOB BASIN_DECIMATE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# Costing the candidate edges and summing the quadrics are independent per vertex and run on OpenMP threads;
# the output does not depend on the thread count.
basin_add_library(decimate
  SOURCES ${BASIN_DECIMATE_SOURCES}
  INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${BASIN_OPENMP} $<BUILD_INTERFACE:basin_internal>
  BASIN_PUBLIC core)
