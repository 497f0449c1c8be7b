# Model layer: AD derivatives against finite differences; parameters and choices by name.
nsprc_add_test(model_derivatives_test model/derivatives_test.cpp)
nsprc_add_test(model_parameters_test model/parameters_test.cpp LIBS GTest::gmock)
nsprc_add_test(model_option_fields_test model/option_fields_test.cpp LIBS GTest::gmock)
nsprc_add_test(model_spec_counts_test model/spec_counts_test.cpp)
nsprc_add_test(model_jacobian_coloring_test model/jacobian_coloring_test.cpp LIBS nsprc_model_file)
nsprc_add_test(model_evaluation_cuts_test model/evaluation_cuts_test.cpp LIBS nsprc_model_file)
target_compile_definitions(model_evaluation_cuts_test PRIVATE NSPRC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
nsprc_add_test(model_jacobian_structure_test model/jacobian_structure_test.cpp LIBS nsprc_model_file)
