# libFuzzer targets for the readers of user-given files (NSPRC_BUILD_FUZZERS, clang only). The top
# level instruments the whole build for them (coverage, AddressSanitizer, UBSan); run them with
# scripts/run-fuzzers.sh, which keeps their seed corpora in fuzz/corpus/<target>/ unchanged.

# The readers are compiled here from their sources instead of by linking nsprc_io, so that a fuzz
# build does not compile the numerics (sim, orbit, prc) that they never call.
add_library(nsprc_fuzz_readers STATIC
  ${PROJECT_SOURCE_DIR}/src/nsprc/io/internal/json_text.cpp
  ${PROJECT_SOURCE_DIR}/src/nsprc/io/parameter_file.cpp
  ${PROJECT_SOURCE_DIR}/src/nsprc/io/run_summary.cpp)
target_link_libraries(nsprc_fuzz_readers PUBLIC nsprc_model PRIVATE nlohmann_json::nlohmann_json)

# The model-file loader, the same way (it needs only the model layer and toml++).
find_package(tomlplusplus REQUIRED)
add_library(nsprc_fuzz_model_file STATIC ${NSPRC_MODEL_FILE_SOURCES})
target_link_libraries(nsprc_fuzz_model_file PUBLIC nsprc_model PRIVATE tomlplusplus::tomlplusplus)

# nsprc_add_fuzzer(NAME [LIBS ...]): NAME.cpp against the readers, the built-in models and LIBS.
function(nsprc_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cpp fuzz_checks.h)
  target_link_libraries(${name} PRIVATE nsprc_fuzz_readers nsprc_models ${ARG_LIBS})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

nsprc_add_fuzzer(parameter_file_fuzzer)
nsprc_add_fuzzer(run_summary_fuzzer)
nsprc_add_fuzzer(model_file_fuzzer LIBS nsprc_fuzz_model_file)
