find_package(benchmark REQUIRED)

# Space-time clustering at the paper's Table 1 sizes (input generation not timed).
add_executable(cluster_bench cluster_bench.cpp)
target_link_libraries(cluster_bench PRIVATE mstamp_core mstamp_warnings benchmark::benchmark)
