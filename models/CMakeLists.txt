# Built-in models: one folder each (equations, README, test); the registry maps CLI names to them.
add_library(nsprc_models
  registry.cpp
  sns_hip/sns_hip.cpp
  stuart_landau/stuart_landau.cpp
  square_walls/square_walls.cpp
  sns_chain/sns_chain.cpp)
target_include_directories(nsprc_models PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/nsprc>)
target_link_libraries(nsprc_models PUBLIC nsprc_model)
set_target_properties(nsprc_models PROPERTIES EXPORT_NAME models)
add_library(nsprc::models ALIAS nsprc_models)
