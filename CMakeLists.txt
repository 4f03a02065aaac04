# mstamp: programmable animation texturing with motion stamps.
cmake_minimum_required(VERSION 3.20)
project(mstamp VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(MSTAMP_BUILD_TESTS "Build the tests" ON)
option(MSTAMP_BUILD_BENCH "Build the benchmarks" ON)
set(MSTAMP_SANITIZE "" CACHE STRING "Sanitizers to enable, e.g. address,undefined")
# libFuzzer targets (tests/fuzz): a build of their own with clang, every target instrumented for
# coverage and built with ASan + UBSan.
option(MSTAMP_FUZZ "Build the libFuzzer targets (clang; implies MSTAMP_SANITIZE=address,undefined)" OFF)
if(MSTAMP_FUZZ)
    if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
        message(FATAL_ERROR "MSTAMP_FUZZ needs clang (e.g. CXX=clang++-14 with a fresh build folder)")
    endif()
    set(MSTAMP_SANITIZE "address,undefined" CACHE STRING "" FORCE)
endif()

# Every target links this for the project's warning flags.
add_library(mstamp_warnings INTERFACE)
target_compile_options(mstamp_warnings INTERFACE -Wall -Wextra -Wdouble-promotion)
if(MSTAMP_SANITIZE)
    # Undefined behaviour aborts (a test or fuzz run fails) instead of printing and going on.
    target_compile_options(mstamp_warnings INTERFACE -fsanitize=${MSTAMP_SANITIZE} -fno-sanitize-recover=all
                                                     -fno-omit-frame-pointer)
    target_link_options(mstamp_warnings INTERFACE -fsanitize=${MSTAMP_SANITIZE})
endif()
if(MSTAMP_FUZZ)
    target_compile_options(mstamp_warnings INTERFACE -fsanitize=fuzzer-no-link)
endif()

find_package(PkgConfig REQUIRED)
find_package(TBB REQUIRED)
find_package(glm REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# Debian ships OpenVDB's find module outside CMake's default search path.
list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
find_package(OpenVDB REQUIRED)
pkg_check_modules(LUA REQUIRED IMPORTED_TARGET lua5.4)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
pkg_check_modules(OCIO REQUIRED IMPORTED_TARGET OpenColorIO)
find_package(embree 3 REQUIRED)

add_subdirectory(core)
add_subdirectory(stamps)
add_subdirectory(render)
add_subdirectory(scenes)
add_subdirectory(tools)

if(MSTAMP_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
