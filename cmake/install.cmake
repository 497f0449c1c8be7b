# Installs the libraries, their public headers and a CMake package, so that other projects can
# use nsprc with find_package(nsprc) and link nsprc::sim, nsprc::models, ...
include(CMakePackageConfigHelpers)

install(TARGETS nsprc_model nsprc_sim nsprc_io nsprc_models EXPORT nsprcTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS nsprc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/nsprc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h"
        PATTERN "cvode_solver.h" EXCLUDE    # SUNDIALS stays behind the sim layer
        PATTERN "summary_json.h" EXCLUDE)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/src/nsprc/generated/nsprc/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/nsprc)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/models DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/nsprc
        FILES_MATCHING PATTERN "*.h")

set(config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/nsprc)
install(EXPORT nsprcTargets NAMESPACE nsprc:: DESTINATION ${config_dir})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/nsprcConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/nsprcConfig.cmake
                              INSTALL_DESTINATION ${config_dir})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/nsprcConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/nsprcConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/nsprcConfigVersion.cmake
        DESTINATION ${config_dir})
