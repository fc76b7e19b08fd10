# Segmentation library, and the project's one mesh type, IO and shape generators.
file(GLOB BASIN_SEG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(basin_seg ${BASIN_SEG_SOURCES})
add_library(basin::seg ALIAS basin_seg)
target_include_directories(basin_seg PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(basin_seg PUBLIC OpenMeshCore Eigen3::Eigen)
# The per-vertex height passes are independent per vertex; on 2 cores they run about twice as fast
# (bench/segment_bench BM_Height), and the result does not depend on the thread count.
find_package(OpenMP)
if(OpenMP_CXX_FOUND)
  target_link_libraries(basin_seg PRIVATE OpenMP::OpenMP_CXX)
endif()
target_compile_definitions(basin_seg PUBLIC _USE_MATH_DEFINES)
basin_warnings(basin_seg)
