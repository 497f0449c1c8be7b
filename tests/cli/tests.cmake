# The CLI binary, run as a user would: listings, one short simulation, bad input -> exit code 2.
nsprc_add_test(cli_test cli/cli_test.cpp LABEL unit LIBS nlohmann_json::nlohmann_json GTest::gmock)
target_compile_definitions(cli_test PRIVATE NSPRC_CLI="$<TARGET_FILE:nsprc>")
add_dependencies(cli_test nsprc)
# nsprc rerun: every command repeated from its summary.json writes the same files.
nsprc_add_test(rerun_cli_test cli/rerun_cli_test.cpp LABEL unit
               LIBS nlohmann_json::nlohmann_json GTest::gmock)
target_compile_definitions(rerun_cli_test PRIVATE NSPRC_CLI="$<TARGET_FILE:nsprc>")
add_dependencies(rerun_cli_test nsprc)
# SIGINT/SIGTERM at random moments: the output folder is one run's, whole (a few seconds).
nsprc_add_test(interrupt_cli_test cli/interrupt_cli_test.cpp LABEL validation
               LIBS nlohmann_json::nlohmann_json GTest::gmock)
target_compile_definitions(interrupt_cli_test PRIVATE NSPRC_CLI="$<TARGET_FILE:nsprc>")
add_dependencies(interrupt_cli_test nsprc)
# Model files on the command line: every command reads them, check, errors, rerun.
nsprc_add_test(model_file_cli_test cli/model_file_cli_test.cpp LABEL unit LIBS GTest::gmock)
target_compile_definitions(model_file_cli_test PRIVATE NSPRC_CLI="$<TARGET_FILE:nsprc>"
                           NSPRC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(model_file_cli_test nsprc)
# Network files on the command line: check, coupling, rerun; pipes and folders of other files.
nsprc_add_test(network_cli_test cli/network_cli_test.cpp LABEL unit LIBS GTest::gmock)
target_compile_definitions(network_cli_test PRIVATE NSPRC_CLI="$<TARGET_FILE:nsprc>")
add_dependencies(network_cli_test nsprc)
