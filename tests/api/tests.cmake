# The api layer: records, statuses, reports, the run context and rerun.
nsprc_add_test(api_runs_test api/runs_test.cpp LIBS nsprc_api GTest::gmock)
# nsprc coupling: an interrupt at every point leaves a consistent record and folder; atol names.
nsprc_add_test(api_coupling_run_test api/coupling_run_test.cpp
               LIBS nsprc_api nlohmann_json::nlohmann_json GTest::gmock)
