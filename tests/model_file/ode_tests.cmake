# XPPAUT import: the .ode fixtures in model_file/ode converted to model files (valid TOML, read
# back with toml++), refusals at their line and column, mutated inputs; and nsprc import-ode.
find_package(tomlplusplus REQUIRED)
nsprc_add_test(ode_import_test model_file/ode_import_test.cpp
               LIBS nsprc_ode_import tomlplusplus::tomlplusplus GTest::gmock)
target_compile_definitions(ode_import_test PRIVATE
                           NSPRC_ODE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/model_file/ode")
nsprc_add_test(ode_import_cli_test model_file/ode_import_cli_test.cpp LIBS GTest::gmock)
target_compile_definitions(ode_import_cli_test PRIVATE NSPRC_CLI="$<TARGET_FILE:nsprc>"
                           NSPRC_ODE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/model_file/ode")
add_dependencies(ode_import_cli_test nsprc)
# The converted fixtures read by the model-file loader, and their cycles found.
nsprc_add_test(ode_import_loads_test model_file/ode_import_loads_test.cpp
               LIBS nsprc_ode_import nsprc_model_file nsprc_orbit)
target_compile_definitions(ode_import_loads_test PRIVATE
                           NSPRC_ODE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/model_file/ode")
