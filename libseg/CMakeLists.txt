add_library(basin_seg
  src/mesh.cpp
  src/io.cpp
  src/shapes.cpp
  src/topology.cpp
  src/curvature.cpp
  src/graph.cpp
  src/watershed.cpp
  src/merge.cpp
  src/segment.cpp)
add_library(basin::seg ALIAS basin_seg)
target_include_directories(basin_seg PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(basin_seg PUBLIC OpenMeshCore Eigen3::Eigen)
target_compile_definitions(basin_seg PUBLIC _USE_MATH_DEFINES)
basin_warnings(basin_seg)
