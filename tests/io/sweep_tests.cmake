# The sweep's output files, while it runs and at the end.
nsprc_add_test(io_sweep_output_test io/sweep_output_test.cpp
               LIBS nsprc_io nlohmann_json::nlohmann_json GTest::gmock)
# A sweep's tables read back, for merging shards.
nsprc_add_test(io_sweep_table_test io/sweep_table_test.cpp LIBS nsprc_io GTest::gmock)
