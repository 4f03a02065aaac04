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
    core/mesh_geometry_test.cpp
    core/obj_io_test.cpp
    core/ply_io_test.cpp
    core/selection_test.cpp
    core/sequence_test.cpp
    core/vdb_points_test.cpp
)
target_link_libraries(core_tests PRIVATE mstamp_core mstamp_warnings GTest::gtest_main OpenVDB::openvdb)
gtest_discover_tests(core_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 60
    ${MSTAMP_TEST_PROPERTIES})

# End-to-end tests of the command line: run the mstamp binary, check exit codes and output.
add_executable(cli_tests
    cli/cli_test.cpp
    cli/input_cli_test.cpp
)
target_compile_definitions(cli_tests PRIVATE
    MSTAMP_BINARY="$<TARGET_FILE:mstamp>"
    MSTAMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(cli_tests PRIVATE mstamp_core mstamp_warnings GTest::gtest_main OpenVDB::openvdb)
add_dependencies(cli_tests mstamp)
gtest_discover_tests(cli_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 60
    ${MSTAMP_TEST_PROPERTIES})

if(MSTAMP_BUILD_BENCH)
    add_subdirectory(bench)
endif()
