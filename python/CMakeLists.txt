# `import nsprc`: the C++ extension _nsprc over the api layer, and the Python package around it,
# assembled in the build tree (build/python/nsprc/) so that PYTHONPATH=build/python works.
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
find_package(pybind11 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "pybind11 or Python 3 not found: the Python module is not built")
  return()
endif()

pybind11_add_module(_nsprc NO_EXTRAS
  src/module.cpp
  src/model.cpp
  src/options.cpp
  src/records.cpp
  src/records_bench.cpp
  src/records_bruteforce.cpp
  src/records_cycle.cpp
  src/records_sensitivity.cpp
  src/records_simulate.cpp
  src/records_sweep.cpp
  src/records_coupling.cpp)
target_link_libraries(_nsprc PRIVATE nsprc_api)
set(package_dir ${CMAKE_CURRENT_BINARY_DIR}/nsprc)
set_target_properties(_nsprc PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})
file(GLOB package_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/nsprc/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/nsprc/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/nsprc/py.typed)
foreach(file ${package_files})
  get_filename_component(name ${file} NAME)
  configure_file(${file} ${package_dir}/${name} COPYONLY)
endforeach()
set(NSPRC_PYTHON_DIR ${CMAKE_CURRENT_BINARY_DIR} PARENT_SCOPE)
set(NSPRC_PYTHON ${Python3_EXECUTABLE} PARENT_SCOPE)

# cmake --install: the package under the install prefix, where the interpreter keeps its own
# packages relative to its prefix (lib/python3/dist-packages for Debian's, lib/python3.X/
# site-packages in a virtual environment). So --prefix /usr installs for Debian's interpreter,
# the prefix of a virtual environment into it, and any other prefix P into P/that path, for
# PYTHONPATH; DESTDIR stages any of them. An absolute NSPRC_PYTHON_INSTALL_DIR is used as given.
# --component python installs the package alone.
execute_process(
  COMMAND ${Python3_EXECUTABLE} -c
          "import os, sys; print(os.path.relpath(sys.argv[1], sys.prefix))" ${Python3_SITEARCH}
  OUTPUT_VARIABLE site_relative OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE failed)
if(failed OR site_relative MATCHES "^\\.\\.")  # not under its prefix: the usual layout
  set(site_relative lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages)
endif()
set(NSPRC_PYTHON_INSTALL_DIR ${site_relative} CACHE PATH
    "Where cmake --install puts the nsprc package (relative: under the install prefix)")
install(TARGETS _nsprc LIBRARY DESTINATION ${NSPRC_PYTHON_INSTALL_DIR}/nsprc COMPONENT python)
install(FILES ${package_files} DESTINATION ${NSPRC_PYTHON_INSTALL_DIR}/nsprc COMPONENT python)
