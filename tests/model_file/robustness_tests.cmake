# Model-file loader: inputs the fuzzer found or that stress it (long sums, deep chains, odd bytes)
# end in a model or an InputError, quickly.
nsprc_add_test(model_file_robustness_test model_file/loader_robustness_test.cpp LIBS nsprc_model_file)
