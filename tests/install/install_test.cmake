# The installed package, tested as a user sees it (ctest runs this with cmake -P):
#   1. `cmake --install` the build into a fresh prefix outside the source tree;
#   2. check the layout: headers, static and shared libraries with their SONAME, CMake package, basin.pc;
#   3. copy tests/consumer/ out of the tree, configure it with find_package(basin 0.3 CONFIG), build it, run its
#      C++ program (shared and static) and its C program, and check what they print;
#   4. compile and run the C program and the C++ program again with `pkg-config --cflags --libs basin` only;
#   5. move the installed tree elsewhere and run a program inside it without LD_LIBRARY_PATH: the shared
#      libraries find each other through their RUNPATH $ORIGIN;
#   6. import the installed Python module, when one was built.
# Inputs (-D): BUILD_DIR SOURCE_DIR LIBDIR INCLUDEDIR C_COMPILER CXX_COMPILER; optional EXTRA_FLAGS (the
# sanitizer flags of an instrumented build), PYTHON and PYTHON_DIR (the module's install dir, relative).
cmake_minimum_required(VERSION 3.20)

foreach(var BUILD_DIR SOURCE_DIR LIBDIR INCLUDEDIR C_COMPILER CXX_COMPILER)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "install_test: -D${var}=... is required")
  endif()
endforeach()

# A fresh directory outside the source tree (the build tree may lie inside it).
if(DEFINED ENV{TMPDIR} AND IS_DIRECTORY "$ENV{TMPDIR}")
  set(tmp "$ENV{TMPDIR}")
else()
  set(tmp /tmp)
endif()
string(RANDOM LENGTH 10 suffix)
set(work "${tmp}/basin-install-test-${suffix}")
file(REMOVE_RECURSE "${work}")
file(MAKE_DIRECTORY "${work}")
set(prefix "${work}/prefix")
message(STATUS "install_test: working in ${work}")

function(fail message)
  message(FATAL_ERROR "install_test: ${message}\n(the work directory ${work} is kept)")
endfunction()

# run(NAME cmd...): runs a command, fails with its output unless it exits 0; its stdout lands in NAME_OUT.
function(run name)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " cmd "${ARGN}")
    fail("${name} failed (${rc}): ${cmd}\n${out}\n${err}")
  endif()
  set(${name}_OUT "${out}" PARENT_SCOPE)
endfunction()

function(expect name text regex)
  if(NOT text MATCHES "${regex}")
    fail("${name}: output does not match '${regex}':\n${text}")
  endif()
endfunction()

# The consumer prints the cube's segmentation and decimation; these are the facts it must report.
function(check_consumer_output name text)
  expect(${name} "${text}" "regions 6\n")
  expect(${name} "${text}" "faces 3072 -> ([0-9]+) \\(target 308\\)")
  string(REGEX MATCH "faces 3072 -> ([0-9]+)" _ "${text}")
  if(CMAKE_MATCH_1 GREATER 308 OR CMAKE_MATCH_1 LESS 40)
    fail("${name}: ${CMAKE_MATCH_1} faces after decimating to 308")
  endif()
endfunction()

# 1. Install.
run(install ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")

# 2. Layout.
set(lib "${prefix}/${LIBDIR}")
foreach(f "${INCLUDEDIR}/basin.h" "${INCLUDEDIR}/basin/segment.hpp" "${INCLUDEDIR}/basin/decimate.hpp"
          "${INCLUDEDIR}/basin/mesh.hpp" "${LIBDIR}/cmake/basin/basinConfig.cmake"
          "${LIBDIR}/cmake/basin/basinConfigVersion.cmake" "${LIBDIR}/cmake/basin/basinTargets.cmake"
          "${LIBDIR}/pkgconfig/basin.pc" bin/basin)
  if(NOT EXISTS "${prefix}/${f}")
    fail("${f} was not installed")
  endif()
endforeach()
foreach(name core io volume seg decimate c)
  foreach(f libbasin_${name}.a libbasin_${name}.so.0.3.0 libbasin_${name}.so.0.3 libbasin_${name}.so)
    if(NOT EXISTS "${lib}/${f}")
      fail("${LIBDIR}/${f} was not installed")
    endif()
  endforeach()
  run(readelf readelf -d "${lib}/libbasin_${name}.so.0.3.0")
  expect("SONAME of libbasin_${name}" "${readelf_OUT}" "Library soname: \\[libbasin_${name}\\.so\\.0\\.3\\]")
endforeach()
# The graph of the libraries: the decimator needs the core alone, the segmentation no io or volume library.
function(expect_needed name needed forbidden)
  run(readelf readelf -d "${lib}/libbasin_${name}.so.0.3.0")
  foreach(n ${needed})
    expect("libbasin_${name} needs libbasin_${n}" "${readelf_OUT}" "Shared library: \\[libbasin_${n}\\.so\\.0\\.3\\]")
  endforeach()
  foreach(n ${forbidden})
    if(readelf_OUT MATCHES "Shared library: \\[libbasin_${n}\\.so")
      fail("libbasin_${name}.so needs libbasin_${n}.so:\n${readelf_OUT}")
    endif()
  endforeach()
endfunction()
expect_needed(decimate "core" "seg;io;volume;c")
expect_needed(seg "core" "io;volume;decimate;c")
expect_needed(io "core" "seg;volume;decimate;c")
expect_needed(core "" "seg;io;volume;decimate;c")
# The C library exports exactly the functions basin.h declares.
file(READ "${prefix}/${INCLUDEDIR}/basin.h" header)
string(REGEX MATCHALL "BASIN_API[^;(\n]* \\**(basin_[a-z_]+)\\(" declared "${header}")
list(TRANSFORM declared REPLACE "^.*(basin_[a-z_]+)\\($" "\\1")
list(SORT declared)
run(nm nm -D --defined-only "${lib}/libbasin_c.so")
string(REGEX MATCHALL "[^\n]+" symbols "${nm_OUT}")
set(exported "")
foreach(line ${symbols})
  string(REGEX REPLACE "^[0-9a-f]* *[A-Za-z] " "" name "${line}")
  list(APPEND exported "${name}")
endforeach()
list(SORT exported)
list(LENGTH declared declared_count)
if(declared_count LESS 9 OR NOT exported STREQUAL declared)
  fail("libbasin_c.so exports\n  ${exported}\nbut basin.h declares\n  ${declared}")
endif()

# 3. The consumer project, built from a copy outside the source tree.
file(COPY "${SOURCE_DIR}/tests/consumer/" DESTINATION "${work}/consumer")
set(flags "")
if(EXTRA_FLAGS)
  set(flags -DCMAKE_C_FLAGS=${EXTRA_FLAGS} -DCMAKE_CXX_FLAGS=${EXTRA_FLAGS} -DCMAKE_EXE_LINKER_FLAGS=${EXTRA_FLAGS})
endif()
run(configure ${CMAKE_COMMAND} -S "${work}/consumer" -B "${work}/consumer/build" -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_C_COMPILER=${C_COMPILER}
    -DCMAKE_CXX_COMPILER=${CXX_COMPILER} ${flags})
expect(configure "${configure_OUT}" "basin 0\\.3\\.0 from ${prefix}/")
run(build ${CMAKE_COMMAND} --build "${work}/consumer/build" -j2)
foreach(program consumer consumer_static consumer_decimate consumer_c)
  run(${program} "${work}/consumer/build/${program}")
  check_consumer_output(${program} "${${program}_OUT}")
  message(STATUS "install_test: ${program}:\n${${program}_OUT}")
endforeach()
expect(consumer "${consumer_OUT}" "regions kept 6\n")
expect(consumer_decimate "${consumer_decimate_OUT}" "regions kept 6\n")
expect(consumer_c "${consumer_c_OUT}" "^basin 0\\.3\\.0\n")
# The shared build really uses the installed shared libraries, and the static one none of them.
run(ldd ldd "${work}/consumer/build/consumer")
expect("ldd consumer" "${ldd_OUT}" "libbasin_seg\\.so\\.0\\.3 => ${lib}/libbasin_seg\\.so\\.0\\.3")
# The decimator alone: basin::decimate brings the core and nothing of the segmentation.
run(ldd_decimate ldd "${work}/consumer/build/consumer_decimate")
expect("ldd consumer_decimate" "${ldd_decimate_OUT}" "libbasin_core\\.so\\.0\\.3 => ${lib}/libbasin_core\\.so\\.0\\.3")
if(ldd_decimate_OUT MATCHES "libbasin_(seg|io|volume)")
  fail("consumer_decimate loads more than the decimator and the core:\n${ldd_decimate_OUT}")
endif()
run(ldd_static ldd "${work}/consumer/build/consumer_static")
if(ldd_static_OUT MATCHES "libbasin")
  fail("consumer_static loads a shared basin library:\n${ldd_static_OUT}")
endif()

# 4. pkg-config.
find_program(PKG_CONFIG pkg-config)
if(NOT PKG_CONFIG)
  fail("pkg-config is not installed (scripts/install-deps.sh installs it)")
endif()
set(ENV{PKG_CONFIG_PATH} "${lib}/pkgconfig")
run(modversion ${PKG_CONFIG} --modversion basin)
expect("pkg-config --modversion" "${modversion_OUT}" "^0\\.3\\.0")
run(pcflags ${PKG_CONFIG} --cflags --libs basin)
string(STRIP "${pcflags_OUT}" pcflags)
expect("pkg-config --cflags --libs" "${pcflags}" "-I${prefix}/${INCLUDEDIR}")
separate_arguments(pcflags UNIX_COMMAND "${pcflags}")
separate_arguments(extra UNIX_COMMAND "${EXTRA_FLAGS}")
set(ENV{LD_LIBRARY_PATH} "${lib}")
run(cc ${C_COMPILER} -std=c99 -Wall -Wextra -Werror ${extra} "${work}/consumer/consumer_c.c" -o "${work}/pc_c"
    ${pcflags})
run(pc_c "${work}/pc_c")
check_consumer_output(pkg-config-c "${pc_c_OUT}")
run(cxx ${CXX_COMPILER} -std=c++17 ${extra} "${work}/consumer/consumer.cpp" -o "${work}/pc_cxx" ${pcflags})
run(pc_cxx "${work}/pc_cxx")
check_consumer_output(pkg-config-c++ "${pc_cxx_OUT}")

# 5. A moved tree. The program lives in the tree and finds libbasin_c through its own RUNPATH ($ORIGIN/../lib);
# it needs libbasin_c alone (--as-needed), so libbasin_c's siblings are found only through libbasin_c's RUNPATH.
unset(ENV{LD_LIBRARY_PATH})
run(cc_moved ${C_COMPILER} -std=c99 ${extra} "${work}/consumer/consumer_c.c" -o "${prefix}/bin/consumer_c"
    -Wl,--as-needed ${pcflags} "-Wl,-rpath,\$ORIGIN/../${LIBDIR}" -Wl,--enable-new-dtags)
run(readelf_moved readelf -d "${prefix}/bin/consumer_c")
if(readelf_moved_OUT MATCHES "Shared library: \\[libbasin_(decimate|seg|core)")
  fail("consumer_c needs more than libbasin_c, so the move would not test the libraries' RUNPATH:\n${readelf_moved_OUT}")
endif()
set(moved "${work}/moved")
file(RENAME "${prefix}" "${moved}")
run(moved_c "${moved}/bin/consumer_c")
check_consumer_output(moved-tree "${moved_c_OUT}")
file(RENAME "${moved}" "${prefix}")

# 6. Python.
if(PYTHON AND PYTHON_DIR)
  set(ENV{PYTHONPATH} "${prefix}/${PYTHON_DIR}")
  # (no semicolon in the code: CMake would split the argument there)
  run(python "${PYTHON}" -c "import basin\nprint(basin.__version__, basin.__file__)")
  expect("import basin" "${python_OUT}" "^0\\.3\\.0 ${prefix}/")
endif()

file(REMOVE_RECURSE "${work}")
message(STATUS "install_test: passed")
