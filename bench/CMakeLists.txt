find_package(benchmark REQUIRED)
add_executable(nsprc_bench simulation_bench.cpp iprc_bench.cpp)
target_link_libraries(nsprc_bench PRIVATE nsprc_models nsprc_prc benchmark::benchmark)
