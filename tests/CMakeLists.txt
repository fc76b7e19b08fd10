find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per file: tests/<stage>_test.cpp.
file(GLOB BASIN_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${BASIN_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE basin_seg basin_decimate GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    BASIN_SHARED_MESHES="${PROJECT_SOURCE_DIR}/../shared/meshes"
    BASIN_CLI="$<TARGET_FILE:basin>")
  foreach(lib basin_metrics basin_render)
    if(TARGET ${lib})
      target_link_libraries(${name} PRIVATE ${lib})
    endif()
  endforeach()
  basin_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()
