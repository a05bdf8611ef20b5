# SPDX-License-Identifier: GPL-3.0-or-later
include(CMakePackageConfigHelpers)
install(EXPORT fuzzynavTargets
        NAMESPACE fuzzynav::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fuzzynav)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/fuzzynavConfig.cmake.in
  ${PROJECT_BINARY_DIR}/fuzzynavConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fuzzynav)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/fuzzynavConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/fuzzynavConfig.cmake ${PROJECT_BINARY_DIR}/fuzzynavConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fuzzynav)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/rulebases ${PROJECT_SOURCE_DIR}/scenarios OPTIONAL
        DESTINATION ${CMAKE_INSTALL_DATADIR}/fuzzynav)
