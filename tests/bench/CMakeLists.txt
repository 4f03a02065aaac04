find_package(benchmark REQUIRED)

# Core benchmarks: selection over a 500k-point frame, and the feature columns it needs.
add_executable(core_bench
    selection_bench.cpp
)
target_link_libraries(core_bench PRIVATE mstamp_core mstamp_warnings benchmark::benchmark_main)

# Brush posing and pose-cache speed: run build/tests/bench/brush_bench.
add_executable(brush_bench brush_bench.cpp)
target_compile_definitions(brush_bench PRIVATE MSTAMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(brush_bench PRIVATE mstamp_stamps mstamp_warnings benchmark::benchmark)

# Renderer throughput vs Embree alone, and the plane-and-sphere reference scene.
add_executable(render_bench render_bench.cpp)
target_link_libraries(render_bench PRIVATE mstamp_render mstamp_warnings benchmark::benchmark TBB::tbb)

# Motion-shader calls per second (fish.lua over 2,578 clusters x 215 frames).
add_executable(shader_bench shader_bench.cpp)
target_compile_definitions(shader_bench PRIVATE MSTAMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(shader_bench PRIVATE mstamp_stamps mstamp_warnings TBB::tbb benchmark::benchmark)

# Space-time clustering at the paper's Table 1 sizes (input generation not timed).
add_executable(cluster_bench cluster_bench.cpp)
target_link_libraries(cluster_bench PRIVATE mstamp_core mstamp_warnings TBB::tbb benchmark::benchmark)

# Demo simulations at their shipped size (issue 4: each under 2 minutes on 2 cores).
add_executable(sim_bench
    sim_bench.cpp
)
target_compile_definitions(sim_bench PRIVATE MSTAMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(sim_bench PRIVATE mstamp_sim mstamp_warnings benchmark::benchmark)

# Shot building blocks: fluid surfacing, per-frame assembly of stamps vs the render of the frame.
add_executable(shot_bench shot_bench.cpp)
target_compile_definitions(shot_bench PRIVATE MSTAMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(shot_bench PRIVATE mstamp_render mstamp_warnings benchmark::benchmark TBB::tbb)

# Frame readers on one thread from the page cache (binary PLY target: >= 1.5 GB/s).
add_executable(reader_bench reader_bench.cpp)
target_link_libraries(reader_bench PRIVATE mstamp_core mstamp_warnings benchmark::benchmark)

# The river of cluster_bench written as a PLY sequence, for tests/bench/cluster_from_files.sh.
add_executable(make_river_sequence make_river_sequence.cpp)
target_link_libraries(make_river_sequence PRIVATE mstamp_core mstamp_warnings)
