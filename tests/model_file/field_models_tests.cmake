# Models that exist only as files, checked against closed forms and the brute force; the tests
# read the files from the source tree.
nsprc_add_test(model_file_field_models_test model_file/field_models_test.cpp
  LIBS nsprc_prc nsprc_model_file LABEL validation)
target_compile_definitions(model_file_field_models_test PRIVATE
  NSPRC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
