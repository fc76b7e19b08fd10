find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Metrics (distance between meshes) and rendering live here; tests, benchmarks and the CLI share them.
foreach(sub metrics render)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()

# Every subcommand is one cmd_*.cpp that registers itself (see cli.hpp), so the glob is the command list.
file(GLOB BASIN_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/basin/*.cpp)
add_executable(basin ${BASIN_CLI_SOURCES})
target_link_libraries(basin PRIVATE basin_seg basin_decimate basin_io basin_volume CLI11::CLI11 nlohmann_json::nlohmann_json)
foreach(lib basin_metrics basin_render)
  if(TARGET ${lib})
    target_link_libraries(basin PRIVATE ${lib})
  endif()
endforeach()
# `basin batch` gives each worker process its share of the cores for the library's OpenMP passes.
find_package(OpenMP)
if(OpenMP_CXX_FOUND)
  target_link_libraries(basin PRIVATE OpenMP::OpenMP_CXX)
endif()
target_compile_definitions(basin PRIVATE BASIN_VERSION="${PROJECT_VERSION}")
basin_warnings(basin)
