find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_executable(basin
  basin/main.cpp
  basin/cli.cpp
  basin/cmd_segment.cpp
  basin/cmd_extract.cpp
  basin/cmd_demo.cpp)
target_link_libraries(basin PRIVATE basin_seg basin_decimate CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(basin PRIVATE BASIN_VERSION="${PROJECT_VERSION}")
basin_warnings(basin)
