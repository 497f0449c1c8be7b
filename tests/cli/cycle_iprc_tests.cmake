# The cycle and iprc commands, run as a user would, against closed-form periods and iPRC structure.
nsprc_add_test(cycle_iprc_cli_test cli/cycle_iprc_cli_test.cpp LABEL unit
               LIBS nlohmann_json::nlohmann_json GTest::gmock)
target_compile_definitions(cycle_iprc_cli_test PRIVATE NSPRC_CLI="$<TARGET_FILE:nsprc>")
add_dependencies(cycle_iprc_cli_test nsprc)
