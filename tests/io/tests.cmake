# io layer: parameter files, CSV text and atomic file writes.
nsprc_add_test(io_parameter_file_test io/parameter_file_test.cpp LIBS nsprc_io GTest::gmock)
nsprc_add_test(io_csv_test io/csv_test.cpp LIBS nsprc_io GTest::gmock)
nsprc_add_test(io_gnuplot_test io/gnuplot_test.cpp LIBS nsprc_io)
nsprc_add_test(io_plot_rows_test io/plot_rows_test.cpp LIBS nsprc_io)
nsprc_add_test(io_sensitivity_output_test io/sensitivity_output_test.cpp
               LIBS nsprc_io nlohmann_json::nlohmann_json GTest::gmock)
nsprc_add_test(io_staged_folder_test io/staged_folder_test.cpp LIBS nsprc_io GTest::gmock)
nsprc_add_test(io_cycle_output_test io/cycle_output_test.cpp LIBS nsprc_io nlohmann_json::nlohmann_json)
# The command a run records, quoted for a shell.
nsprc_add_test(io_provenance_test io/provenance_test.cpp LIBS nsprc_io)
