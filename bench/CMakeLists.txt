find_package(benchmark REQUIRED)
add_executable(nsprc_bench simulation_bench.cpp iprc_bench.cpp model_eval_bench.cpp)
target_link_libraries(nsprc_bench PRIVATE nsprc_models nsprc_prc nsprc_model_file
                      benchmark::benchmark)
target_compile_definitions(nsprc_bench PRIVATE NSPRC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
