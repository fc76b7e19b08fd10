# Segmentation library, and the project's one mesh type, IO and shape generators.
file(GLOB BASIN_SEG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# The per-vertex height passes are independent per vertex; on 2 cores they run about twice as fast
# (bench/segment_bench BM_Height), and the result does not depend on the thread count.
find_package(OpenMP)
set(BASIN_HAVE_OPENMP ${OpenMP_CXX_FOUND} PARENT_SCOPE)
set(seg_openmp "")
if(OpenMP_CXX_FOUND)
  set(seg_openmp OpenMP::OpenMP_CXX)
endif()
# Eigen is used inside the sources only (no public header includes it).
basin_add_library(seg
  SOURCES ${BASIN_SEG_SOURCES}
  INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/include
  PUBLIC OpenMeshCore
  PRIVATE Eigen3::Eigen ${seg_openmp}
  DEFINITIONS _USE_MATH_DEFINES)
