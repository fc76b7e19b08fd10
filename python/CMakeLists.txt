# The Python module `basin` (python/basin_module.cpp) through pybind11 (Debian: python3-pybind11, pybind11-dev,
# python3-dev; the tests also need python3-numpy). Built for the system python, /usr/bin/python3, unless
# Python_EXECUTABLE says otherwise: a pyenv shim may come first on PATH.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3.7 COMPONENTS Interpreter Development.Module QUIET)
if(Python_FOUND)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(STATUS "basin: the Python module is not built (needs python3-dev and pybind11-dev; "
                 "-DBASIN_BUILD_PYTHON=OFF silences this)")
  set(BASIN_PYTHON_BUILT OFF PARENT_SCOPE)
  return()
endif()

# NO_EXTRAS: no LTO and no stripping, so the module builds like the rest under -Werror and keeps its symbols.
pybind11_add_module(basin_python MODULE NO_EXTRAS basin_module.cpp)
# The static libraries go into the module: one self-contained file, nothing to find at import time.
target_link_libraries(basin_python PRIVATE basin_decimate basin_seg basin_io basin_volume)
target_compile_definitions(basin_python PRIVATE BASIN_VERSION="${PROJECT_VERSION}")
set_target_properties(basin_python PROPERTIES OUTPUT_NAME basin LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
basin_warnings(basin_python)

# Where `cmake --install` puts it, relative to the prefix: the interpreter's own layout (Debian's python reads
# lib/python3.X/dist-packages under /usr and /usr/local; other builds site-packages).
if(Python_SITEARCH MATCHES "dist-packages")
  set(_basin_py_packages dist-packages)
else()
  set(_basin_py_packages site-packages)
endif()
set(BASIN_PYTHON_INSTALL_DIR "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/${_basin_py_packages}"
    CACHE STRING "Where the Python module is installed, relative to the prefix")
install(TARGETS basin_python LIBRARY DESTINATION ${BASIN_PYTHON_INSTALL_DIR})

set(BASIN_PYTHON_BUILT ON PARENT_SCOPE)
set(BASIN_PYTHON_EXECUTABLE ${Python_EXECUTABLE} PARENT_SCOPE)
set(BASIN_PYTHON_MODULE_DIR ${CMAKE_CURRENT_BINARY_DIR} PARENT_SCOPE)
