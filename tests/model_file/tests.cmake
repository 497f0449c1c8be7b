# Model files: the loader against the compiled models (field, derivatives, surfaces, walls, the
# iPRC), its errors, and the surfaces it infers.
nsprc_add_test(model_file_equivalence_test model_file/equivalence_test.cpp
               LIBS nsprc_prc nsprc_model_file)
nsprc_add_test(model_file_loader_test model_file/loader_test.cpp LIBS nsprc_model_file GTest::gmock)
nsprc_add_test(model_file_reset_file_test model_file/reset_file_test.cpp
               LIBS nsprc_model_file GTest::gmock)
foreach(test model_file_equivalence_test model_file_loader_test)
  target_compile_definitions(${test} PRIVATE NSPRC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
nsprc_add_test(model_file_digest_test model_file/model_digest_test.cpp LIBS nsprc_model_file)
