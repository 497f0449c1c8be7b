find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per test file, so a failure names its file and builds stay incremental.
# Labels: "unit" (quick, always), "validation" (longer numerical checks; CI runs them too).
function(nsprc_add_test name source)
  cmake_parse_arguments(ARG "" "LABEL" "LIBS" ${ARGN})
  if(NOT ARG_LABEL)
    set(ARG_LABEL unit)
  endif()
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} nsprc_models nsprc_sim GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(${name} PROPERTIES LABELS ${ARG_LABEL} DISCOVERY_TIMEOUT 60)
endfunction()

include(sim/tests.cmake)
include(model/tests.cmake)
include(model_file/tests.cmake)
include(model_file/robustness_tests.cmake)
include(io/tests.cmake)
include(api/tests.cmake)
include(io/sweep_tests.cmake)
include(cli/tests.cmake)
include(cli/cycle_iprc_tests.cmake)
include(cli/bruteforce_compare_tests.cmake)
include(cli/sweep_tests.cmake)
include(cli/sensitivity_tests.cmake)
include(orbit/tests.cmake)
include(prc/tests.cmake)
include(prc/sweep_tests.cmake)
include(examples/tests.cmake)
include(model_file/ode_tests.cmake)
include(model_file/field_models_tests.cmake)
include(network/tests.cmake)

# The Python module, with pytest, when it is built.
if(TARGET _nsprc)
  add_test(NAME python_tests
           COMMAND ${NSPRC_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  # The command line too: the tests compare the module's results and files with its own.
  set_tests_properties(python_tests PROPERTIES LABELS unit
                       ENVIRONMENT "PYTHONPATH=${NSPRC_PYTHON_DIR};NSPRC_SOURCE_DIR=${PROJECT_SOURCE_DIR};NSPRC_CLI=$<TARGET_FILE:nsprc>")
  # A test has no target of its own to depend on: building the module builds the command line.
  add_dependencies(_nsprc nsprc)
endif()
