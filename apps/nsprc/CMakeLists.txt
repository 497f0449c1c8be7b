add_executable(nsprc
  main.cpp
  model_arguments.cpp
  cycle_arguments.cpp
  commands/models_command.cpp
  commands/params_command.cpp
  commands/simulate_command.cpp
  commands/cycle_command.cpp
  commands/iprc_command.cpp)
target_include_directories(nsprc PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nsprc PRIVATE nsprc_io nsprc_models CLI11::CLI11)
