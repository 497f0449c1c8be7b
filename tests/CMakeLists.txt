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
include(model/tests.cmake OPTIONAL)
include(io/tests.cmake OPTIONAL)
include(cli/tests.cmake OPTIONAL)
include(cli/cycle_iprc_tests.cmake OPTIONAL)
include(orbit/tests.cmake)
include(prc/tests.cmake)
include(examples/tests.cmake OPTIONAL)
