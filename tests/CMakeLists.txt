# Tests: unit tests mirroring core/, HAL contract tests, driver tests, closed-loop tests,
# VM tests (tests/vm), fuzzers (tests/fuzz) and benchmarks (tests/bench).
find_package(GTest REQUIRED)
include(GoogleTest)

# GoogleTest and GoogleMock are parsed once per tree, not once per test file: about half of a
# test file's compile time is those headers (measured: a one-test file 38 s without, 18 s with
# the precompiled header on a loaded machine), and CI compiles the suite in three trees.
# A test program whose flags differ from this target's (another -O, a sanitizer) would make GCC
# ignore the .gch and read the headers as text: slower, never wrong.
option(LRNAV_TEST_PCH "Precompile the GoogleTest/GoogleMock headers once for all test programs" ON)
if(LRNAV_TEST_PCH)
  add_library(lrnav_test_pch OBJECT pch/test_pch.cpp)
  target_link_libraries(lrnav_test_pch PRIVATE GTest::gtest GTest::gmock lrnav_warnings)
  target_precompile_headers(lrnav_test_pch PRIVATE <gtest/gtest.h> <gmock/gmock.h> <string> <vector>)
endif()

# lrnav_add_gtest(<name> SOURCES ... [LIBS ...]): one gtest binary, its tests registered
# with ctest one by one.
function(lrnav_add_gtest name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gmock GTest::gtest_main lrnav_warnings)
  if(LRNAV_TEST_PCH)
    target_precompile_headers(${name} REUSE_FROM lrnav_test_pch)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

# Where the shared data sets are (../shared beside the checkout); tests that need them skip
# with a message when they are absent.
get_filename_component(LRNAV_SHARED_DIR ${PROJECT_SOURCE_DIR}/../shared ABSOLUTE)
set(LRNAV_SHARED_DIR ${LRNAV_SHARED_DIR} CACHE PATH "The shared/ folder (data sets, dissertation)")
add_library(lrnav_test_paths INTERFACE)
# LRNAV_EMULATOR: the prefix that runs a target program from a test ("" natively,
# "qemu-aarch64 -L ..." in a cross build); tests that start lrnav use LRNAV_LRNAV_CMD.
string(REPLACE ";" " " LRNAV_EMULATOR_STR "${CMAKE_CROSSCOMPILING_EMULATOR}")
target_compile_definitions(lrnav_test_paths INTERFACE LRNAV_SHARED_DIR="${LRNAV_SHARED_DIR}"
  LRNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}" LRNAV_BINARY_DIR="${PROJECT_BINARY_DIR}"
  LRNAV_EMULATOR="${LRNAV_EMULATOR_STR}"
  LRNAV_LRNAV_CMD="${LRNAV_EMULATOR_STR} ${PROJECT_BINARY_DIR}/firmware/lrnav")

file(GLOB children LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT children)
foreach(child IN LISTS children)
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${child} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt)
    add_subdirectory(${child})
  endif()
endforeach()
