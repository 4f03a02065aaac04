find_package(benchmark REQUIRED)

# Renderer throughput vs Embree alone, and the plane-and-sphere reference scene.
add_executable(render_bench render_bench.cpp)
target_link_libraries(render_bench PRIVATE mstamp_render mstamp_warnings benchmark::benchmark TBB::tbb)
