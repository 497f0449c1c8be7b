# Networks: the composite model of a network file, and the coupling analysis against closed forms.
nsprc_add_test(network_file_test network/network_file_test.cpp LIBS nsprc_model_file nsprc_sim GTest::gmock)
nsprc_add_test(network_coupling_test network/network_coupling_test.cpp LIBS nsprc_prc nsprc_model_file)
target_compile_definitions(network_coupling_test PRIVATE NSPRC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
nsprc_add_test(network_validation_test network/network_validation_test.cpp
               LIBS nsprc_prc nsprc_model_file LABEL validation)
nsprc_add_test(network_monodromy_stream_test network/monodromy_stream_test.cpp
               LIBS nsprc_prc nsprc_model_file)
