find_package(benchmark REQUIRED)
file(GLOB BASIN_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${BASIN_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE basin_seg basin_decimate basin_io basin_volume benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE BASIN_SHARED_MESHES="${PROJECT_SOURCE_DIR}/../shared/meshes")
  foreach(lib basin_metrics basin_render)
    if(TARGET ${lib})
      target_link_libraries(${name} PRIVATE ${lib})
    endif()
  endforeach()
  basin_warnings(${name})
endforeach()
# The decimation peers (Debian packages, called through peers.hpp): the decimate bench and the corpus table.
find_package(meshoptimizer REQUIRED)
foreach(bench decimate_bench attributes_bench)
  if(TARGET ${bench})
    target_link_libraries(${bench} PRIVATE meshoptimizer::meshoptimizer OpenMeshTools)
  endif()
endforeach()
# bench/quality (issue 14): every corpus mesh of corpus.tsv decimated by basin and the peers to the same face
# counts, measured, one table. A plain program, not a Google Benchmark binary; run it through the script
# bench/quality.
add_executable(quality quality.cpp)
target_link_libraries(quality PRIVATE basin_seg basin_decimate basin_io basin_metrics basin_render
                                      meshoptimizer::meshoptimizer OpenMeshTools ${BASIN_OPENMP})
basin_warnings(quality)
if(BASIN_BUILD_TESTS)
  # One small generated mesh at one ratio, few samples: the CSV has its columns and one row per method.
  add_test(NAME quality_smoke
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/quality_smoke.sh $<TARGET_FILE:quality>
                   ${CMAKE_CURRENT_SOURCE_DIR}/corpus_smoke.tsv ${CMAKE_CURRENT_BINARY_DIR}/quality_smoke)
  set_tests_properties(quality_smoke PROPERTIES TIMEOUT 60)
  # bench/psb on one model of two classes of ../shared/psb-train (skipped, exit 2, where it is absent).
  find_package(Python3 COMPONENTS Interpreter QUIET)
  if(Python3_Interpreter_FOUND AND TARGET basin)
    add_test(NAME psb_smoke
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/psb --basin $<TARGET_FILE:basin>
                     --models 1 --only "^(Cup|Mech)$" --variants given,auto --jobs 1
                     --out ${CMAKE_CURRENT_BINARY_DIR}/psb_smoke)
    set_tests_properties(psb_smoke PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 2
                         PASS_REGULAR_EXPRESSION "summary: given [0-9.]+, auto [0-9.]+ over 2 models")
  endif()
endif()
# tinyobjloader (Debian), the OBJ reader the IO bench measures ours against.
if(TARGET io_bench)
  find_package(tinyobjloader QUIET)
  if(tinyobjloader_FOUND)
    target_link_libraries(io_bench PRIVATE tinyobjloader::tinyobjloader_double)
    target_compile_definitions(io_bench PRIVATE BASIN_HAVE_TINYOBJLOADER)
  endif()
endif()
