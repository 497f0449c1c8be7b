# The bruteforce, compare and bench commands, run as a user would, on the quick closed-form models.
nsprc_add_test(bruteforce_compare_cli_test cli/bruteforce_compare_cli_test.cpp LABEL unit
               LIBS nlohmann_json::nlohmann_json GTest::gmock)
target_compile_definitions(bruteforce_compare_cli_test PRIVATE NSPRC_CLI="$<TARGET_FILE:nsprc>")
add_dependencies(bruteforce_compare_cli_test nsprc)
