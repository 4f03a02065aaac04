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

# Unit tests of the stamps library (motion shaders, sandbox, stamp engine); links mstamp_stamps.
add_executable(stamps_tests
    stamps/cluster_view_test.cpp
    stamps/lua_score_test.cpp
    stamps/math_api_test.cpp
    stamps/shader_errors_test.cpp
    stamps/shaders_test.cpp
    stamps/stamps_io_test.cpp
)
target_compile_definitions(stamps_tests PRIVATE MSTAMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(stamps_tests PRIVATE mstamp_stamps mstamp_warnings TBB::tbb GTest::gtest_main)
gtest_discover_tests(stamps_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 60)

# End-to-end tests of the command line: run the mstamp binary, check exit codes and output.
add_executable(cli_tests
    cli/cli_test.cpp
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
