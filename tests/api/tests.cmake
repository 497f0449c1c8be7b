# The api layer: records, statuses, reports, the run context and rerun.
nsprc_add_test(api_runs_test api/runs_test.cpp LIBS nsprc_api GTest::gmock)
