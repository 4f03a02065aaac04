find_package(benchmark REQUIRED)

# Core benchmarks: selection over a 500k-point frame, and the feature columns it needs.
add_executable(core_bench
    selection_bench.cpp
)
target_link_libraries(core_bench PRIVATE mstamp_core mstamp_warnings benchmark::benchmark_main)
