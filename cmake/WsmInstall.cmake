# SPDX-License-Identifier: BSD-3-Clause
# Installs the wsm:: targets with a package config so that find_package(wsm) works.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

get_property(wsm_targets GLOBAL PROPERTY WSM_MODULE_TARGETS)
install(TARGETS ${wsm_targets} EXPORT wsmTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/wsm ${PROJECT_BINARY_DIR}/include/wsm
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
if(TARGET wsm)
  install(TARGETS wsm RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

set(config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/wsm)
install(EXPORT wsmTargets NAMESPACE wsm:: DESTINATION ${config_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/wsm-config.cmake.in
  ${PROJECT_BINARY_DIR}/wsm-config.cmake INSTALL_DESTINATION ${config_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/wsm-config-version.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/wsm-config.cmake ${PROJECT_BINARY_DIR}/wsm-config-version.cmake
  DESTINATION ${config_dir})
