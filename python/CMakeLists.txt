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
  src/records_sweep.cpp)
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

# cmake --install: the package into the interpreter's site-packages (or Python3_SITEARCH).
install(TARGETS _nsprc LIBRARY DESTINATION ${Python3_SITEARCH}/nsprc)
install(FILES ${package_files} DESTINATION ${Python3_SITEARCH}/nsprc)
