find_package(GTest REQUIRED)
include(GoogleTest)

# Sanitizer builds: silence leaks that are OpenVDB's own (see lsan.supp), nothing else.
set(MSTAMP_TEST_PROPERTIES "")
if(MSTAMP_SANITIZE)
    set(MSTAMP_TEST_PROPERTIES PROPERTIES ENVIRONMENT
        "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
endif()

# Unit tests of the core library; links mstamp_core alone.
# OpenVDB is linked only to write .vdb fixtures in the tests (tests/vdb_writer.h).
add_executable(core_tests
    core/features_test.cpp
    core/frame_pattern_test.cpp
    core/json_reader_test.cpp
    core/mesh_geometry_test.cpp
    core/obj_io_test.cpp
    core/gltf_test.cpp
    core/ply_io_test.cpp
    core/read_ahead_test.cpp
    core/selection_test.cpp
    core/sequence_test.cpp
    core/vdb_points_test.cpp
    core/cluster_sums_test.cpp
    core/spatial_clustering_test.cpp
    core/tracking_test.cpp
    core/tracks_io_test.cpp
    core/temporal_selection_test.cpp
    core/coherence_test.cpp
    core/velocity_clustering_test.cpp
    core/screen_radius_test.cpp
    core/track_stats_test.cpp
    core/module_loader_test.cpp
)
target_link_libraries(core_tests PRIVATE mstamp_core mstamp_warnings GTest::gtest_main OpenVDB::openvdb)
add_dependencies(core_tests mstamp_vdb)
target_compile_definitions(core_tests PRIVATE MSTAMP_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(core_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 60
    ${MSTAMP_TEST_PROPERTIES})

# Unit tests of the stamps library (brushes, pose cache, motion shaders, sandbox, stamp engine).
add_executable(stamps_tests
    stamps/brush_test.cpp
    stamps/deform_test.cpp
    stamps/blend_test.cpp
    stamps/pose_cache_test.cpp
    stamps/cluster_view_test.cpp
    stamps/lua_score_test.cpp
    stamps/math_api_test.cpp
    stamps/shader_errors_test.cpp
    stamps/shader_params_test.cpp
    stamps/shaders_test.cpp
    stamps/stamps_io_test.cpp
    stamps/stamp_stats_test.cpp
)
target_compile_definitions(stamps_tests PRIVATE MSTAMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(stamps_tests PRIVATE mstamp_stamps mstamp_warnings TBB::tbb GTest::gtest_main)
gtest_discover_tests(stamps_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 60)

# Unit tests of the demo simulators (tools/sim); links mstamp_sim alone.
add_executable(sim_tests
    sim/cloth_solver_test.cpp
    sim/fluid_solver_test.cpp
    sim/garment_test.cpp
    sim/moving_collider_test.cpp
    sim/neighbour_grid_test.cpp
    sim/sim_config_test.cpp
)
target_compile_definitions(sim_tests PRIVATE MSTAMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(sim_tests PRIVATE mstamp_sim mstamp_warnings TBB::tbb GTest::gtest_main)
gtest_discover_tests(sim_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 60)

# End-to-end tests of the command line: run the mstamp binary, check exit codes and output.
add_executable(cli_tests
    cli/brush_cli_test.cpp
    cli/cli_test.cpp
    cli/input_cli_test.cpp
    cli/cluster_cli_test.cpp
    cli/diff_cli_test.cpp
    cli/farm_cli_test.cpp
    cli/simulate_test.cpp
    cli/scene_cli_test.cpp
    cli/render_cli_test.cpp
    cli/report_cli_test.cpp
    cli/report_html_test.cpp
    cli/export_cli_test.cpp
    cli/color_cli_test.cpp
    cli/shot_golden_test.cpp
    cli/pose_reuse_test.cpp
    cli/turntable_cli_test.cpp
    cli/scene_doc_test.cpp
    cli/scene_errors_test.cpp
)
target_compile_definitions(cli_tests PRIVATE
    MSTAMP_BINARY="$<TARGET_FILE:mstamp>"
    MSTAMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(cli_tests PRIVATE mstamp_render mstamp_core mstamp_warnings GTest::gtest_main OpenVDB::openvdb)
add_dependencies(cli_tests mstamp)
gtest_discover_tests(cli_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 60
    ${MSTAMP_TEST_PROPERTIES})

# Farm rendering through a real single-node Slurm (tools/slurm_local.sh, as root): frames match a
# local render byte for byte, a cancelled task is resubmitted. Skipped (exit 77) without Slurm.
add_test(NAME slurm_farm
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/farm/slurm_farm_test.sh $<TARGET_FILE:mstamp> ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_farm PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 420 RUN_SERIAL TRUE)

if(MSTAMP_BUILD_BENCH)
    add_subdirectory(bench)
endif()

# libFuzzer targets (a clang build of their own, -DMSTAMP_FUZZ=ON; see tests/fuzz/run_fuzzers.sh).
if(MSTAMP_FUZZ)
    add_subdirectory(fuzz)
endif()

# Unit and physics tests of the renderer; links mstamp_render alone.
add_executable(render_tests
    render/base_geometry_test.cpp
    render/bsdf_test.cpp
    render/contact_sheet_test.cpp
    render/cryptomatte_test.cpp
    render/display_test.cpp
    render/furnace_test.cpp
    render/motion_blur_test.cpp
    render/golden_test.cpp
    render/adaptive_test.cpp
    render/transparent_shadows_test.cpp
    render/ray_offset_test.cpp
    render/instance_lights_test.cpp
    render/errors_test.cpp
    render/sampler_test.cpp
    render/shot_frame_test.cpp
    render/surfacing_test.cpp
    render/turntable_test.cpp
)
target_compile_definitions(render_tests PRIVATE MSTAMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(render_tests PRIVATE mstamp_render mstamp_warnings GTest::gtest_main TBB::tbb)
gtest_discover_tests(render_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 60)
