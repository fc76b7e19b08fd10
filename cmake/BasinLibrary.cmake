# basin_add_library(NAME SOURCES ... INCLUDE_DIR DIR [PUBLIC ...] [PRIVATE ...] [DEFINITIONS ...]
#                   [BASIN_PUBLIC name ...] [BASIN_PRIVATE name ...] [C_INTERFACE])
#
# One library, two variants from one compile. The sources are built once as position-independent objects
# (basin_NAME_objects) and linked twice:
#   basin_NAME         static archive libbasin_NAME.a: what the tools, tests and benchmarks link (aliases basin::NAME
#                      and basin::NAME_static), exported as basin::NAME_static;
#   basin_NAME_shared  shared library libbasin_NAME.so.0.3.0 with SONAME libbasin_NAME.so.0.3 (alias
#                      basin::NAME_shared), exported as basin::NAME_shared. While the major version is 0 a
#                      minor version may change the ABI (as 0.2.0 did basin.h's reports), so the SONAME
#                      carries the minor version too.
# A second configure with BUILD_SHARED_LIBS would compile everything twice and give one install tree two build
# directories to agree; here both variants come from the same objects, so they cannot differ.
# PUBLIC/PRIVATE are ordinary dependencies of both variants; BASIN_PUBLIC/BASIN_PRIVATE name other basin libraries,
# linked static-to-static and shared-to-shared. Headers under INCLUDE_DIR are installed to the include directory.
# C++ libraries ask their users for C++17 (their headers need it). C_INTERFACE marks a library whose headers are
# plain C: no C++ standard is imposed on its users and only the functions its headers mark are exported.
function(basin_add_library name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "C_INTERFACE" "INCLUDE_DIR"
                        "SOURCES;PUBLIC;PRIVATE;DEFINITIONS;BASIN_PUBLIC;BASIN_PRIVATE")
  set(base basin_${name})
  add_library(${base}_objects OBJECT ${arg_SOURCES})
  set_target_properties(${base}_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_include_directories(${base}_objects PUBLIC $<BUILD_INTERFACE:${arg_INCLUDE_DIR}>)
  set(deps_public ${arg_PUBLIC})
  set(deps_private ${arg_PRIVATE})
  foreach(dep ${arg_BASIN_PUBLIC})
    list(APPEND deps_public basin_${dep})
  endforeach()
  foreach(dep ${arg_BASIN_PRIVATE})
    list(APPEND deps_private basin_${dep})
  endforeach()
  target_link_libraries(${base}_objects PUBLIC ${deps_public} PRIVATE ${deps_private})
  target_compile_definitions(${base}_objects PUBLIC ${arg_DEFINITIONS})
  if(arg_C_INTERFACE)
    set_target_properties(${base}_objects PROPERTIES C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden
                                                     VISIBILITY_INLINES_HIDDEN ON)
  endif()
  basin_warnings(${base}_objects)

  add_library(${base} STATIC $<TARGET_OBJECTS:${base}_objects>)
  add_library(${base}_shared SHARED $<TARGET_OBJECTS:${base}_objects>)
  foreach(variant static shared)
    if(variant STREQUAL "static")
      set(target ${base})
      set(suffix "")
    else()
      set(target ${base}_shared)
      set(suffix "_shared")
    endif()
    set(pub ${arg_PUBLIC})
    set(priv ${arg_PRIVATE})
    foreach(dep ${arg_BASIN_PUBLIC})
      list(APPEND pub basin_${dep}${suffix})
    endforeach()
    foreach(dep ${arg_BASIN_PRIVATE})
      list(APPEND priv basin_${dep}${suffix})
    endforeach()
    target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${arg_INCLUDE_DIR}>)
    target_link_libraries(${target} PUBLIC ${pub} PRIVATE ${priv})
    target_compile_definitions(${target} PUBLIC ${arg_DEFINITIONS})
    if(NOT arg_C_INTERFACE)
      target_compile_features(${target} PUBLIC cxx_std_17)
    endif()
    set_target_properties(${target} PROPERTIES OUTPUT_NAME ${base} EXPORT_NAME ${name}_${variant})
    add_library(basin::${name}_${variant} ALIAS ${target})
  endforeach()
  add_library(basin::${name} ALIAS ${base})
  # Installed beside each other, the shared libraries find their siblings through $ORIGIN, so a tree installed
  # under any prefix (or moved) works without LD_LIBRARY_PATH.
  set(soversion ${PROJECT_VERSION_MAJOR})
  if(PROJECT_VERSION_MAJOR EQUAL 0)
    set(soversion ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  endif()
  set_target_properties(${base}_shared PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${soversion}
                                                  INSTALL_RPATH "$ORIGIN")
  set_property(GLOBAL APPEND PROPERTY BASIN_INSTALL_TARGETS ${base} ${base}_shared)
  install(DIRECTORY ${arg_INCLUDE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
          FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h")
endfunction()
