nsprc_add_test(prc_closed_form_iprc_test prc/closed_form_iprc_test.cpp LIBS nsprc_prc)
nsprc_add_test(prc_dense_iprc_test prc/dense_iprc_test.cpp LIBS nsprc_prc)
nsprc_add_test(prc_sns_hip_iprc_test prc/sns_hip_iprc_test.cpp LIBS nsprc_prc LABEL validation)
nsprc_add_test(prc_bruteforce_iprc_test prc/bruteforce_iprc_test.cpp LIBS nsprc_prc LABEL validation)
nsprc_add_test(prc_bruteforce_settling_test prc/bruteforce_settling_test.cpp LIBS nsprc_prc)
nsprc_add_test(prc_shift_settling_test prc/shift_settling_test.cpp LIBS nsprc_prc)
nsprc_add_test(prc_once_per_period_events_test prc/once_per_period_events_test.cpp LIBS nsprc_prc)
nsprc_add_test(prc_period_sensitivity_test prc/period_sensitivity_test.cpp LIBS nsprc_prc)
nsprc_add_test(prc_sns_hip_sensitivity_test prc/sns_hip_sensitivity_test.cpp LIBS nsprc_prc)
nsprc_add_test(prc_sensitivity_analysis_test prc/sensitivity_analysis_test.cpp
  LIBS nsprc_prc nsprc_model_file)
nsprc_add_test(prc_linear_flow_status_test prc/linear_flow_status_test.cpp LIBS nsprc_prc)
nsprc_add_test(prc_parallel_for_test prc/parallel_for_test.cpp LIBS nsprc_prc)
nsprc_add_test(prc_interruption_test prc/interruption_test.cpp LIBS nsprc_prc)
nsprc_add_test(prc_iprc_status_test prc/iprc_status_test.cpp LIBS nsprc_prc)
nsprc_add_test(prc_small_states_test prc/small_states_test.cpp LIBS nsprc_prc)
# Resets against their closed forms, from the models' files in the source tree.
nsprc_add_test(prc_reset_closed_form_test prc/reset_closed_form_test.cpp
  LIBS nsprc_prc nsprc_model_file)
target_compile_definitions(prc_reset_closed_form_test PRIVATE NSPRC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
nsprc_add_test(prc_filippov_closed_form_test prc/filippov_closed_form_test.cpp
  LIBS nsprc_prc nsprc_model_file)
target_compile_definitions(prc_filippov_closed_form_test PRIVATE NSPRC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
nsprc_add_test(prc_sns_hip_sticking_test prc/sns_hip_sticking_test.cpp LIBS nsprc_prc LABEL validation)
