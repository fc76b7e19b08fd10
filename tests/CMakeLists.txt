find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per file: tests/<stage>_test.cpp.
#
# The test drivers compile with less optimisation than the libraries they test: the work is in the libraries
# (built as configured), and GoogleTest's macros make the drivers slow to optimise. Under the sanitizers a
# driver took 35 s at -O2 -g and 15 s at -O0 -g1 (tests/decimate_test.cpp), which is most of CI's time.
if(BASIN_SANITIZE)
  set(basin_test_driver_flags -O0 -g1)
else()
  set(basin_test_driver_flags -O1)
endif()
file(GLOB BASIN_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${BASIN_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE ${basin_test_driver_flags})
  target_link_libraries(${name} PRIVATE basin_seg basin_decimate basin_io basin_volume GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    BASIN_SHARED_MESHES="${PROJECT_SOURCE_DIR}/../shared/meshes"
    BASIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    BASIN_CLI="$<TARGET_FILE:basin>")
  foreach(lib basin_metrics basin_render)
    if(TARGET ${lib})
      target_link_libraries(${name} PRIVATE ${lib})
    endif()
  endforeach()
  basin_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()
# threads_test sets the OpenMP thread count itself, and sizes its mesh by the libraries' parallel threshold.
target_link_libraries(threads_test PRIVATE ${BASIN_OPENMP} basin_internal)

# The C API from C: c_api_test.c is compiled as C99 and linked against the shared libbasin_c, as a C program
# would be (its cube generator is tests/consumer/cube_mesh.h, shared with the installed-package consumer).
add_executable(c_api_test c_api_test.c)
set_target_properties(c_api_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_include_directories(c_api_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(c_api_test PRIVATE basin_c_shared m)
basin_warnings(c_api_test)
add_test(NAME c_api_test COMMAND c_api_test)
set_tests_properties(c_api_test PROPERTIES TIMEOUT 120)

# The installed package: tests/install/install_test.cmake installs this build into a fresh prefix outside the
# source tree, builds tests/consumer/ against it with find_package(basin) and with pkg-config, and runs it. In
# the sanitizer build the consumer is instrumented the same way (a program linking instrumented libraries must
# load the sanitizer runtime first).
set(basin_consumer_flags "")
if(BASIN_SANITIZE)
  set(basin_consumer_flags "-fsanitize=address,undefined -fno-omit-frame-pointer")
endif()
set(basin_install_python "")
if(BASIN_PYTHON_BUILT AND NOT BASIN_SANITIZE)
  set(basin_install_python -DPYTHON=${BASIN_PYTHON_EXECUTABLE} -DPYTHON_DIR=${BASIN_PYTHON_INSTALL_DIR})
endif()
add_test(NAME install_consumer
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DLIBDIR=${CMAKE_INSTALL_LIBDIR} -DINCLUDEDIR=${CMAKE_INSTALL_INCLUDEDIR}
                 -DC_COMPILER=${CMAKE_C_COMPILER} -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 "-DEXTRA_FLAGS=${basin_consumer_flags}" ${basin_install_python}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.cmake)
set_tests_properties(install_consumer PROPERTIES TIMEOUT 600)

# The Python module, with the system python and numpy (exit 77, a skip, where numpy is missing). In the
# sanitizer build python itself is not instrumented, so the runtimes are preloaded for the module, and leak
# checking is off: the interpreter never frees some of its own allocations at exit. Buffer and UB checks stay on
# (the C API test checks the same library calls for leaks).
if(BASIN_PYTHON_BUILT)
  set(basin_python_env "PYTHONPATH=${BASIN_PYTHON_MODULE_DIR}")
  set(basin_python_test ON)
  if(BASIN_SANITIZE)
    set(basin_python_test OFF)
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE asan_lib
                      OUTPUT_STRIP_TRAILING_WHITESPACE)
      execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libubsan.so OUTPUT_VARIABLE ubsan_lib
                      OUTPUT_STRIP_TRAILING_WHITESPACE)
      if(IS_ABSOLUTE "${asan_lib}" AND EXISTS "${asan_lib}" AND IS_ABSOLUTE "${ubsan_lib}" AND EXISTS "${ubsan_lib}")
        list(APPEND basin_python_env "LD_PRELOAD=${asan_lib} ${ubsan_lib}"
             "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
        set(basin_python_test ON)
      endif()
    endif()
    if(NOT basin_python_test)
      message(STATUS "basin: python_module test off in this sanitizer build (no libasan.so to preload)")
    endif()
  endif()
  if(basin_python_test)
    add_test(NAME python_module COMMAND ${BASIN_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_basin.py)
    set_tests_properties(python_module PROPERTIES ENVIRONMENT "${basin_python_env}" SKIP_RETURN_CODE 77 TIMEOUT 300)
  endif()
endif()
