find_package(benchmark REQUIRED)

# Demo simulations at their shipped size (issue 4: each under 2 minutes on 2 cores).
add_executable(sim_bench
    sim_bench.cpp
)
target_compile_definitions(sim_bench PRIVATE MSTAMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(sim_bench PRIVATE mstamp_sim mstamp_warnings benchmark::benchmark)
