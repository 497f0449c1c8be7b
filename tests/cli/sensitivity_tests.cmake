# The sensitivity command, run as a user would: closed-form dT/dp, the sorted table, the check.
nsprc_add_test(sensitivity_cli_test cli/sensitivity_cli_test.cpp LABEL unit
               LIBS nlohmann_json::nlohmann_json GTest::gmock)
target_compile_definitions(sensitivity_cli_test PRIVATE NSPRC_CLI="$<TARGET_FILE:nsprc>"
                           NSPRC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(sensitivity_cli_test nsprc)
