# Install rules for headers, the exported CMake package and the pkg-config file.
include(CMakePackageConfigHelpers)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/doline DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT dolineTargets NAMESPACE doline:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/doline)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/dolineConfig.cmake.in
  ${PROJECT_BINARY_DIR}/dolineConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/doline)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/dolineConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/dolineConfig.cmake ${PROJECT_BINARY_DIR}/dolineConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/doline)

# pkg-config: one package "doline" with every library, most dependent first.
get_property(_libs GLOBAL PROPERTY DOLINE_LIBRARIES)
list(REVERSE _libs)
set(DOLINE_PC_LIBS "")
foreach(l IN LISTS _libs)
  string(APPEND DOLINE_PC_LIBS " -l${l}")
endforeach()
# The prefix is found relative to the .pc file so `cmake --install --prefix P` stays relocatable.
file(RELATIVE_PATH DOLINE_PC_UP "/root/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/root")
configure_file(${PROJECT_SOURCE_DIR}/cmake/doline.pc.in ${PROJECT_BINARY_DIR}/doline.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/doline.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
