# Metrics between meshes (surface distance, normal deviation, boundary keeping): shared by the CLI, the tests
# and the benchmarks.
add_library(basin_metrics STATIC src/metrics.cpp)
add_library(basin::metrics ALIAS basin_metrics)
target_include_directories(basin_metrics PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(basin_metrics PUBLIC basin_core $<BUILD_INTERFACE:basin_internal>)
basin_warnings(basin_metrics)
# Closest-point queries are independent per block of samples: OpenMP spreads them over the cores, with the same
# result on any thread count (bench/metrics_bench).
find_package(OpenMP)
if(OpenMP_CXX_FOUND)
  target_link_libraries(basin_metrics PRIVATE OpenMP::OpenMP_CXX)
endif()
