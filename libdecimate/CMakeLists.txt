# Decimation library: consumes integer labels, knows nothing of how they were made. It may include
# basin/mesh.hpp (and basin/error.hpp) of libseg and nothing else of it.
file(GLOB BASIN_DECIMATE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(BASIN_DECIMATE_SOURCES)
  add_library(basin_decimate ${BASIN_DECIMATE_SOURCES})
else()
  add_library(basin_decimate INTERFACE)
endif()
add_library(basin::decimate ALIAS basin_decimate)
if(BASIN_DECIMATE_SOURCES)
  target_include_directories(basin_decimate PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
  target_link_libraries(basin_decimate PUBLIC basin_seg)
  basin_warnings(basin_decimate)
endif()
