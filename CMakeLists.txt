# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.25)
project(lrnav VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
include(GNUInstallDirs)

option(LRNAV_BUILD_TESTS "Build unit, contract and closed-loop tests" ON)
option(LRNAV_BUILD_BENCH "Build Google Benchmark targets" ON)
option(LRNAV_WERROR "Treat warnings as errors in project code" ON)
option(LRNAV_FUZZ "Build the libFuzzer targets (clang; see tests/fuzz)" OFF)
set(LRNAV_SANITIZE "" CACHE STRING "Sanitizers for the whole build, e.g. address,undefined or thread")
if(LRNAV_SANITIZE)
  add_compile_options(-fsanitize=${LRNAV_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${LRNAV_SANITIZE})
endif()

# Frame size of the firmware build (the core is a template over it; see core/frame.h).
set(LRNAV_FRAME_W 32 CACHE STRING "Frame width used by the firmware")
set(LRNAV_FRAME_H 24 CACHE STRING "Frame height used by the firmware")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
# toml++ is used header-only in its no-exceptions mode (parse() returns a parse_result):
# Debian's shared library is built with exceptions, so its ABI is not the one we want.
set_target_properties(PkgConfig::TOMLPP PROPERTIES
  INTERFACE_COMPILE_OPTIONS ""
  INTERFACE_LINK_LIBRARIES ""
  INTERFACE_LINK_OPTIONS ""
  INTERFACE_COMPILE_DEFINITIONS "TOML_HEADER_ONLY=1;TOML_EXCEPTIONS=0;TOML_ENABLE_FORMATTERS=1")

# Warnings for everything the project writes.
add_library(lrnav_warnings INTERFACE)
# -Wno-restrict: GCC 12 reports false positives inside std::string concatenation at -O3
# (GCC bug 105329), which the Release cross builds use.
target_compile_options(lrnav_warnings INTERFACE -Wall -Wextra -Wshadow -Wconversion -Wno-sign-conversion
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>
  $<$<BOOL:${LRNAV_WERROR}>:-Werror>)

# The repository root is the include root: #include "core/frame.h".
add_library(lrnav_includes INTERFACE)
target_include_directories(lrnav_includes INTERFACE ${PROJECT_SOURCE_DIR})
target_compile_definitions(lrnav_includes INTERFACE
  LRNAV_FRAME_W=${LRNAV_FRAME_W} LRNAV_FRAME_H=${LRNAV_FRAME_H})

add_subdirectory(core)
add_subdirectory(hal)
add_subdirectory(drivers)
add_subdirectory(firmware)

include(cmake/packaging.cmake)

if(LRNAV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
