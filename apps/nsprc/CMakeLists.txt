add_executable(nsprc
  main.cpp
  model_arguments.cpp
  progress_bar.cpp
  run_printer.cpp
  commands/analysis_commands.cpp
  commands/check_command.cpp
  commands/models_command.cpp
  commands/params_command.cpp
  commands/rerun_command.cpp
  commands/sweep_merge_command.cpp
  commands/import_ode_command.cpp)
target_include_directories(nsprc PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nsprc PRIVATE nsprc_api CLI11::CLI11)
target_link_libraries(nsprc PRIVATE nsprc_ode_import)
