# Decimation library: consumes integer labels, knows nothing of how they were made. It may include
# basin/mesh.hpp (and basin/error.hpp) of libseg and nothing else of it.
file(GLOB BASIN_DECIMATE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# Costing the candidate edges and summing the quadrics are independent per vertex and run on OpenMP threads;
# the output does not depend on the thread count.
find_package(OpenMP)
set(decimate_openmp "")
if(OpenMP_CXX_FOUND)
  set(decimate_openmp OpenMP::OpenMP_CXX)
endif()
basin_add_library(decimate
  SOURCES ${BASIN_DECIMATE_SOURCES}
  INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${decimate_openmp}
  BASIN_PUBLIC seg)
