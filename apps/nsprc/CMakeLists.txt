add_executable(nsprc
  main.cpp
  model_arguments.cpp
  cycle_arguments.cpp
  bruteforce_arguments.cpp
  progress_bar.cpp
  commands/models_command.cpp
  commands/params_command.cpp
  commands/simulate_command.cpp
  commands/cycle_command.cpp
  commands/iprc_command.cpp
  commands/bruteforce_command.cpp
  commands/compare_command.cpp
  commands/sensitivity_command.cpp
  commands/sweep_command.cpp
  commands/bench_command.cpp)
target_include_directories(nsprc PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nsprc PRIVATE nsprc_io nsprc_models CLI11::CLI11)
