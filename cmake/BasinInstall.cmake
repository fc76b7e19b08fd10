# What `cmake --install` puts in place (GNUInstallDirs layout):
#   include/basin.h, include/basin/*.hpp                 the C API and the C++ headers
#   lib/libbasin_{core,io,volume,seg,decimate,c}.{a,so.0.3.0}  static and shared variants (SONAME libbasin_*.so.0.3)
#   lib/cmake/basin/basin{Config,ConfigVersion,Targets}*.cmake
#   lib/pkgconfig/basin.pc
#   bin/basin                                            the CLI
include(CMakePackageConfigHelpers)

set(BASIN_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/basin CACHE STRING "Where basinConfig.cmake is installed")
set(BASIN_PKGCONFIG_DIR ${CMAKE_INSTALL_LIBDIR}/pkgconfig CACHE STRING "Where basin.pc is installed")

get_property(basin_install_targets GLOBAL PROPERTY BASIN_INSTALL_TARGETS)
install(TARGETS ${basin_install_targets} EXPORT basinTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT basinTargets NAMESPACE basin:: DESTINATION ${BASIN_CMAKE_DIR})
if(TARGET basin)
  install(TARGETS basin RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/basinConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/basinConfig.cmake INSTALL_DESTINATION ${BASIN_CMAKE_DIR})
# Before 1.0 a minor release may change the API, so 0.1 accepts 0.1.x only.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/basinConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/basinConfig.cmake ${PROJECT_BINARY_DIR}/basinConfigVersion.cmake
        DESTINATION ${BASIN_CMAKE_DIR})

# basin.pc is written at install time, when the prefix is known (`cmake --install --prefix P` may differ from
# CMAKE_INSTALL_PREFIX); under DESTDIR it names the final prefix, as a package needs.
if(BASIN_HAVE_OPENMP)
  set(BASIN_PC_LIBS_PRIVATE "-fopenmp")
endif()
set(BASIN_PC_PREFIX "@BASIN_PC_PREFIX@")
configure_file(${CMAKE_CURRENT_LIST_DIR}/basin.pc.in ${PROJECT_BINARY_DIR}/basin.pc.in @ONLY)
install(CODE "
  set(BASIN_PC_PREFIX \"\${CMAKE_INSTALL_PREFIX}\")
  configure_file(\"${PROJECT_BINARY_DIR}/basin.pc.in\" \"${PROJECT_BINARY_DIR}/basin.pc\" @ONLY)")
install(FILES ${PROJECT_BINARY_DIR}/basin.pc DESTINATION ${BASIN_PKGCONFIG_DIR})
