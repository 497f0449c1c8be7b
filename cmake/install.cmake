# Installs the libraries, their public headers and a CMake package, so that other projects can
# use nsprc with find_package(nsprc) and link nsprc::sim, nsprc::models, ...
include(CMakePackageConfigHelpers)

# The public headers need C++20 (e.g. DiscreteState's defaulted operator==): say so on the
# exported base target, so that a project using find_package(nsprc) compiles them as C++20
# without setting CMAKE_CXX_STANDARD itself (GCC 12 and Clang 15 still default to C++17).
target_compile_features(nsprc_model PUBLIC cxx_std_20)

install(TARGETS nsprc_model nsprc_model_file nsprc_sim nsprc_orbit nsprc_prc nsprc_io nsprc_models nsprc_api
        EXPORT nsprcTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS nsprc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/nsprc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h"
        PATTERN "internal" EXCLUDE)  # each layer's private headers (SUNDIALS, nlohmann-json)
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
