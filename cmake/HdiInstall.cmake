# Install rules and the CMake package config (find_package(hdisim) -> hdi::core, hdi::airbearing, ...).
include_guard(GLOBAL)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

get_property(hdi_targets GLOBAL PROPERTY HDI_LIBRARY_TARGETS)
install(TARGETS ${hdi_targets} EXPORT hdisimTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(lib core airbearing disk contact suspension simulation)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/lib${lib}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
if(TARGET hdi)
  install(TARGETS hdi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(EXPORT hdisimTargets NAMESPACE hdi:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hdisim)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/hdisimConfig.cmake.in
  ${PROJECT_BINARY_DIR}/hdisimConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hdisim)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/hdisimConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/hdisimConfig.cmake ${PROJECT_BINARY_DIR}/hdisimConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/FindSuiteSparseUmfpack.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hdisim)
