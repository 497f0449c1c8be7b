cmake_minimum_required(VERSION 3.22)
project(nsprc VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(NSPRC_BUILD_TESTS "Build the test suite" ON)
option(NSPRC_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(NSPRC_BUILD_PYTHON "Build the Python module (when pybind11 and Python 3 are found)" ON)
# libFuzzer targets (clang only): instruments everything built with it, so give it its own build
# folder (scripts/run-fuzzers.sh does) and build only the fuzz targets there.
option(NSPRC_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang)" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

include(GNUInstallDirs)
# The libraries also go into the Python extension, a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-Wall -Wextra -Wno-missing-field-initializers)
if(NSPRC_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "NSPRC_BUILD_FUZZERS needs clang for libFuzzer "
                        "(configure with -DCMAKE_CXX_COMPILER=clang++-14)")
  endif()
  set(nsprc_fuzz_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all)
  add_compile_options(-fsanitize=fuzzer-no-link ${nsprc_fuzz_sanitizers} -fno-omit-frame-pointer)
  add_link_options(${nsprc_fuzz_sanitizers})
endif()

add_subdirectory(src/nsprc)
add_subdirectory(models)
add_subdirectory(apps/nsprc)
if(NSPRC_BUILD_PYTHON AND NOT NSPRC_BUILD_FUZZERS)
  # Debian's interpreter, the one python3-numpy and python3-pytest are installed for, unless
  # another is named.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  add_subdirectory(python)
endif()

if(NSPRC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(NSPRC_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(NSPRC_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

include(cmake/install.cmake)
