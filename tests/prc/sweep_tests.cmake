# Parameter sweeps against closed forms, thread determinism and recorded failures.
nsprc_add_test(prc_parameter_sweep_test prc/parameter_sweep_test.cpp LIBS nsprc_prc)
