find_package(benchmark REQUIRED)

# Motion-shader calls per second (fish.lua over 2,578 clusters x 215 frames).
add_executable(shader_bench shader_bench.cpp)
target_compile_definitions(shader_bench PRIVATE MSTAMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(shader_bench PRIVATE mstamp_stamps mstamp_warnings TBB::tbb benchmark::benchmark)
