# Parameter sweeps against closed forms, thread determinism and recorded failures.
nsprc_add_test(prc_parameter_sweep_test prc/parameter_sweep_test.cpp LIBS nsprc_prc)
# Sweep shards: K/N as typed, and the assignment of points to shards.
nsprc_add_test(prc_sweep_shard_test prc/sweep_shard_test.cpp LIBS nsprc_prc GTest::gmock)
