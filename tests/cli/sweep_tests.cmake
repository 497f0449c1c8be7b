# The sweep command, run as a user would: closed-form periods, thread determinism, bad ranges, and
# the SNS hip's rebound rhythm (a few seconds).
nsprc_add_test(sweep_cli_test cli/sweep_cli_test.cpp LABEL unit
               LIBS nlohmann_json::nlohmann_json GTest::gmock)
target_compile_definitions(sweep_cli_test PRIVATE NSPRC_CLI="$<TARGET_FILE:nsprc>")
add_dependencies(sweep_cli_test nsprc)
# Sweeps in shards: three merged are the single run; bad shards and merges named (a few seconds).
nsprc_add_test(sweep_shard_cli_test cli/sweep_shard_cli_test.cpp LABEL unit
               LIBS nlohmann_json::nlohmann_json GTest::gmock)
target_compile_definitions(sweep_shard_cli_test PRIVATE NSPRC_CLI="$<TARGET_FILE:nsprc>")
add_dependencies(sweep_shard_cli_test nsprc)
