# libFuzzer targets (BASIN_BUILD_FUZZ, clang only). The top-level CMakeLists instruments the whole build with
# -fsanitize=fuzzer-no-link,address,undefined in this mode, so the libraries the targets link are covered and
# checked too; scripts/fuzz-smoke.sh configures such a build of its own and runs every target briefly.
function(basin_fuzzer name src)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE basin_seg basin_decimate basin_io basin_volume)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  basin_warnings(${name})
  list(APPEND BASIN_FUZZERS ${name})
  set(BASIN_FUZZERS ${BASIN_FUZZERS} PARENT_SCOPE)
endfunction()

set(BASIN_FUZZERS "")
foreach(format obj off ply stl gltf glb)
  basin_fuzzer(fuzz_load_${format} load_fuzzer.cpp)
  target_compile_definitions(fuzz_load_${format} PRIVATE BASIN_FUZZ_FORMAT="${format}")
endforeach()
basin_fuzzer(fuzz_load_nrrd nrrd_fuzzer.cpp)
basin_fuzzer(fuzz_segment_decimate segment_decimate_fuzzer.cpp)

# The seed corpus generator (a plain program: ASan and UBSan, no libFuzzer main).
add_executable(fuzz_make_corpus make_corpus.cpp)
target_link_libraries(fuzz_make_corpus PRIVATE basin_seg basin_decimate basin_io basin_volume)
basin_warnings(fuzz_make_corpus)

add_custom_target(fuzzers DEPENDS ${BASIN_FUZZERS} fuzz_make_corpus)
