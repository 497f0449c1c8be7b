# What an external user does, from scratch: installs the nsprc build to a scratch prefix,
# configures and builds an example project against it with find_package(nsprc), and runs it.
# Run with cmake -P and
#   BUILD_DIR      the main build directory (already built)
#   PREFIX         scratch install prefix (recreated)
#   EXAMPLE_DIR    the example's source directory
#   EXAMPLE_BUILD  the example's build directory (recreated)
#   EXAMPLE        the example's executable name
#   OUT_DIR        where the example runs and writes its output (recreated)
#   INIT_CACHE     initial cache for the example's configure: compiler, package locations
cmake_minimum_required(VERSION 3.22)
foreach(var BUILD_DIR PREFIX EXAMPLE_DIR EXAMPLE_BUILD EXAMPLE OUT_DIR INIT_CACHE)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_example.cmake: ${var} is not set")
  endif()
endforeach()

# From scratch, so that a header or file missing from the install rules cannot hide behind a
# copy left by an earlier run.
file(REMOVE_RECURSE ${PREFIX} ${EXAMPLE_BUILD} ${OUT_DIR})
file(MAKE_DIRECTORY ${OUT_DIR})

function(run step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE output ERROR_VARIABLE output)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " command "${ARGN}")
    message(FATAL_ERROR "${step} failed (${rc}): ${command}\n${output}")
  endif()
endfunction()

run("install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX})
run("configure" ${CMAKE_COMMAND} -C ${INIT_CACHE} -S ${EXAMPLE_DIR} -B ${EXAMPLE_BUILD})
run("build" ${CMAKE_COMMAND} --build ${EXAMPLE_BUILD} --parallel 2)

execute_process(COMMAND ${EXAMPLE_BUILD}/${EXAMPLE} ${OUT_DIR} WORKING_DIRECTORY ${OUT_DIR}
                RESULT_VARIABLE rc OUTPUT_VARIABLE output ERROR_VARIABLE output)
message("${output}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${EXAMPLE} failed (${rc})")
endif()
if(NOT EXISTS ${OUT_DIR}/iprc.csv)
  message(FATAL_ERROR "${EXAMPLE} did not write ${OUT_DIR}/iprc.csv")
endif()
