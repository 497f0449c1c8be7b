# A user-defined model built outside the nsprc tree, against an installed nsprc:
#   cmake -S examples/relay_oscillator -B build-relay -DCMAKE_PREFIX_PATH=<nsprc install prefix>
#   cmake --build build-relay && build-relay/relay_oscillator [output dir]
cmake_minimum_required(VERSION 3.22)
project(relay_oscillator LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Brings nsprc::model, ::sim, ::orbit, ::prc, ::io, ::models and their dependencies (Eigen,
# SUNDIALS); the C++20 requirement of the headers comes with the targets.
find_package(nsprc REQUIRED)

add_executable(relay_oscillator relay_oscillator.cpp)
target_link_libraries(relay_oscillator PRIVATE nsprc::prc)
