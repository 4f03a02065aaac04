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

# Unit tests of the demo simulators (tools/sim); links mstamp_sim alone.
add_executable(sim_tests
    sim/cloth_solver_test.cpp
    sim/fluid_solver_test.cpp
    sim/neighbour_grid_test.cpp
    sim/sim_config_test.cpp
)
target_compile_definitions(sim_tests PRIVATE MSTAMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(sim_tests PRIVATE mstamp_sim mstamp_warnings TBB::tbb GTest::gtest_main)
gtest_discover_tests(sim_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 60)

# End-to-end tests of the command line: run the mstamp binary, check exit codes and output.
add_executable(cli_tests
    cli/cli_test.cpp
    cli/simulate_test.cpp
)
target_compile_definitions(cli_tests PRIVATE
    MSTAMP_BINARY="$<TARGET_FILE:mstamp>"
    MSTAMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(cli_tests PRIVATE mstamp_core mstamp_warnings GTest::gtest_main)
add_dependencies(cli_tests mstamp)
gtest_discover_tests(cli_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 60)

if(MSTAMP_BUILD_BENCH)
    add_subdirectory(bench)
endif()
