# Software renderer (z-buffer, PNG through libpng), and the comparison report built on it and the metrics.
# Textures: PNG through libpng, JPEG through libjpeg (libjpeg62-turbo-dev), the formats glTF and OBJ assets use.
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
file(GLOB BASIN_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(basin_render STATIC ${BASIN_RENDER_SOURCES})
add_library(basin::render ALIAS basin_render)
target_include_directories(basin_render PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(basin_render PUBLIC basin_seg basin_metrics basin_decimate basin_io PRIVATE PNG::PNG JPEG::JPEG nlohmann_json::nlohmann_json)
basin_warnings(basin_render)
