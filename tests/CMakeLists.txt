find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests of the core library; links mstamp_core alone.
add_executable(core_tests
    core/frame_pattern_test.cpp
    core/ply_io_test.cpp
    core/sequence_test.cpp
)
target_link_libraries(core_tests PRIVATE mstamp_core mstamp_warnings GTest::gtest_main)
gtest_discover_tests(core_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 60)

# End-to-end tests of the command line: run the mstamp binary, check exit codes and output.
add_executable(cli_tests
    cli/cli_test.cpp
    cli/diff_cli_test.cpp
)
target_compile_definitions(cli_tests PRIVATE
    MSTAMP_BINARY="$<TARGET_FILE:mstamp>"
    MSTAMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(cli_tests PRIVATE mstamp_core mstamp_render mstamp_warnings GTest::gtest_main)
add_dependencies(cli_tests mstamp)
gtest_discover_tests(cli_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 60)

if(MSTAMP_BUILD_BENCH)
    add_subdirectory(bench)
endif()

# Unit and physics tests of the renderer; links mstamp_render alone.
add_executable(render_tests
    render/bsdf_test.cpp
    render/furnace_test.cpp
    render/golden_test.cpp
    render/errors_test.cpp
    render/sampler_test.cpp
)
target_compile_definitions(render_tests PRIVATE MSTAMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(render_tests PRIVATE mstamp_render mstamp_warnings GTest::gtest_main TBB::tbb)
gtest_discover_tests(render_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 60)
