# The examples/ projects, built as an external user would: install nsprc to a scratch prefix under
# the build tree, find_package(nsprc) from the example, build it and run it (it checks its own
# results and fails on a bad cycle or iPRC). Needs the main build to be complete, as ctest does.
set(nsprc_example_prefix ${CMAKE_BINARY_DIR}/example-install)

function(nsprc_add_example_test name executable)
  set(build ${CMAKE_BINARY_DIR}/example-build/${name})
  # The example is configured with the main build's compiler and finds nsprc's dependencies where
  # the main build found them.
  set(init ${CMAKE_BINARY_DIR}/example-build/${name}-init.cmake)
  set(prefix_path ${nsprc_example_prefix} ${CMAKE_PREFIX_PATH})
  set(content
      "set(CMAKE_BUILD_TYPE Release CACHE STRING \"\")\n"
      "set(CMAKE_CXX_COMPILER \"${CMAKE_CXX_COMPILER}\" CACHE FILEPATH \"\")\n"
      "set(CMAKE_PREFIX_PATH \"${prefix_path}\" CACHE STRING \"\")\n")
  foreach(package Eigen3 SUNDIALS nlohmann_json)
    if(${package}_DIR)
      list(APPEND content "set(${package}_DIR \"${${package}_DIR}\" CACHE PATH \"\")\n")
    endif()
  endforeach()
  string(JOIN "" content ${content})
  file(CONFIGURE OUTPUT ${init} CONTENT "${content}" @ONLY)

  add_test(NAME example_${name}
           COMMAND ${CMAKE_COMMAND}
                   -DBUILD_DIR=${CMAKE_BINARY_DIR}
                   -DPREFIX=${nsprc_example_prefix}
                   -DEXAMPLE_DIR=${PROJECT_SOURCE_DIR}/examples/${name}
                   -DEXAMPLE_BUILD=${build}
                   -DEXAMPLE=${executable}
                   -DOUT_DIR=${CMAKE_BINARY_DIR}/example-out/${name}
                   -DINIT_CACHE=${init}
                   -P ${CMAKE_CURRENT_LIST_DIR}/run_example.cmake)
  # RUN_SERIAL: it shares the install prefix with any other example test, and its compile would
  # contend for the cores with the other tests.
  set_tests_properties(example_${name} PROPERTIES LABELS unit RUN_SERIAL TRUE TIMEOUT 300)
endfunction()

nsprc_add_example_test(relay_oscillator relay_oscillator)
