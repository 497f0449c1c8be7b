# One library target per layer; dependencies point one way: model <- sim <- orbit <- prc <- io <- api.
configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/nsprc/version.h @ONLY)

add_library(nsprc_model
  model/hybrid_model.cpp
  model/model_spec.cpp
  model/active_field.cpp
  model/jacobian_coloring.cpp
  model/format.cpp
  model/option_fields.cpp)
target_include_directories(nsprc_model PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(nsprc_model PUBLIC Eigen3::Eigen)

find_package(tomlplusplus REQUIRED)
# The built-in models' files, compiled in (model_file/builtin_model_files.h): NAME=PATH each.
set(NSPRC_BUILTIN_MODEL_FILES
  sns-hip=models/sns_hip/sns_hip.toml
  stuart-landau=models/stuart_landau/stuart_landau.toml
  square-walls=models/square_walls/square_walls.toml)
set(NSPRC_BUILTIN_MODEL_ENTRIES "")
foreach(entry IN LISTS NSPRC_BUILTIN_MODEL_FILES)
  string(REPLACE "=" ";" pair "${entry}")
  list(GET pair 0 name)
  list(GET pair 1 path)
  file(READ ${PROJECT_SOURCE_DIR}/${path} text)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${path})
  string(APPEND NSPRC_BUILTIN_MODEL_ENTRIES
         "      {\"${name}\", \"${path}\", R\"nsprc_model_file(${text})nsprc_model_file\"},\n")
endforeach()
configure_file(model_file/builtin_model_files.cpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/builtin_model_files.cpp @ONLY)
# The loader's sources, listed once: the fuzz build compiles them too (fuzz/CMakeLists.txt).
set(NSPRC_MODEL_FILE_SOURCES
  ${CMAKE_CURRENT_BINARY_DIR}/generated/builtin_model_files.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/model_file/equation_parser.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/model_file/expression_graph.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/model_file/file_model.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/model_file/graph_text.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/model_file/model_builder.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/model_file/model_digest.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/model_file/model_file_reader.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/model_file/network_file_reader.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/model_file/internal/toml_reader.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/model_file/source_text.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/model_file/tape.cpp)
set(NSPRC_MODEL_FILE_SOURCES ${NSPRC_MODEL_FILE_SOURCES} PARENT_SCOPE)
add_library(nsprc_model_file ${NSPRC_MODEL_FILE_SOURCES})
target_link_libraries(nsprc_model_file PUBLIC nsprc_model PRIVATE tomlplusplus::tomlplusplus)

add_library(nsprc_sim
  sim/accuracy.cpp
  sim/cvode_solver.cpp
  sim/dense_output.cpp
  sim/chunked_doubles.cpp
  sim/hybrid_integrator.cpp
  sim/linear_flow.cpp
  sim/rhythm.cpp
  sim/saltation.cpp
  sim/sundials_kernels.cpp
  sim/simulate.cpp
  sim/trajectory.cpp)
target_link_libraries(nsprc_sim PUBLIC nsprc_model PRIVATE SUNDIALS::cvodes_shared)

add_library(nsprc_orbit
  orbit/coincident_events.cpp
  orbit/cycle_clearances.cpp
  orbit/cycle_measures.cpp
  orbit/limit_cycle.cpp
  orbit/midpoint_newton.cpp
  orbit/monodromy.cpp
  orbit/newton_shooting.cpp)
target_link_libraries(nsprc_orbit PUBLIC nsprc_sim Threads::Threads)

add_library(nsprc_prc
  prc/adjoint_iprc.cpp
  prc/propagator_sweep.cpp
  prc/bruteforce_iprc.cpp
  prc/event_jumps.cpp
  prc/finite_difference_sensitivity.cpp
  prc/iprc_agreement.cpp
  prc/interaction_function.cpp
  prc/model_cycle.cpp
  prc/connected_groups.cpp
  prc/network_coupling.cpp
  prc/network_instances.cpp
  prc/network_lock_checks.cpp
  prc/network_locks.cpp
  prc/network_phase_model.cpp
  prc/network_start.cpp
  prc/once_per_period_events.cpp
  prc/parallel_for.cpp
  prc/parameter_forcing.cpp
  prc/parameter_sweep.cpp
  prc/period_sensitivity.cpp
  prc/phase_locking.cpp
  prc/phase_shift_meter.cpp
  prc/rhythm_signature.cpp
  prc/sensitivity_analysis.cpp
  prc/shape_agreement.cpp
  prc/shape_response.cpp
  prc/shift_settling.cpp
  prc/sweep_shard.cpp)
target_link_libraries(nsprc_prc PUBLIC nsprc_orbit)

add_library(nsprc_io
  io/atomic_file.cpp
  io/bench_output.cpp
  io/bruteforce_output.cpp
  io/compare_output.cpp
  io/coupling_output.cpp
  io/csv.cpp
  io/cycle_output.cpp
  io/gnuplot.cpp
  io/iprc_output.cpp
  io/internal/json_text.cpp
  io/internal/output_folder.cpp
  io/internal/plot_rows.cpp
  io/parameter_file.cpp
  io/provenance.cpp
  io/run_summary.cpp
  io/internal/result_json.cpp
  io/sensitivity_output.cpp
  io/staged_folder.cpp
  io/simulation_output.cpp
  io/internal/state_tables.cpp
  io/internal/summary_json.cpp
  io/sweep_output.cpp
  io/sweep_shard_folder.cpp
  io/sweep_table.cpp)
target_link_libraries(nsprc_io PUBLIC nsprc_prc PRIVATE nlohmann_json::nlohmann_json)

foreach(layer model sim orbit prc io)
  set_target_properties(nsprc_${layer} PROPERTIES EXPORT_NAME ${layer})
  add_library(nsprc::${layer} ALIAS nsprc_${layer})
endforeach()

# The api layer: one call per analysis, returning a run record; the model catalogue.
add_library(nsprc_api
  api/bench_run.cpp
  api/bruteforce_run.cpp
  api/compare_run.cpp
  api/coupling_run.cpp
  api/cycle_run.cpp
  api/iprc_run.cpp
  api/model_catalogue.cpp
  api/report_text.cpp
  api/rerun.cpp
  api/internal/recorded_model.cpp
  api/internal/run_steps.cpp
  api/sensitivity_run.cpp
  api/simulate_run.cpp
  api/sweep_merge.cpp
  api/sweep_run.cpp)
target_link_libraries(nsprc_api PUBLIC nsprc_io nsprc_models nsprc_model_file)
set_target_properties(nsprc_api PROPERTIES EXPORT_NAME api)
add_library(nsprc::api ALIAS nsprc_api)

# The XPPAUT importer: .ode text to model file text (nsprc import-ode).
add_library(nsprc_ode_import STATIC
  model_file/ode_import.cpp
  model_file/internal/ode_expression.cpp
  model_file/internal/ode_lexer.cpp
  model_file/internal/toml_text.cpp)
# The model file's reserved names and limits, so that it writes no file the reader refuses.
target_link_libraries(nsprc_ode_import PUBLIC nsprc_model PRIVATE nsprc_model_file)
