# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.25)
project(lrnav VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(LRNAV_BUILD_TESTS "Build unit, contract and closed-loop tests" ON)
option(LRNAV_BUILD_BENCH "Build Google Benchmark targets" ON)
option(LRNAV_WERROR "Treat warnings as errors in project code" ON)

# Frame size of the firmware build (the core is a template over it; see core/frame.h).
set(LRNAV_FRAME_W 32 CACHE STRING "Frame width used by the firmware")
set(LRNAV_FRAME_H 24 CACHE STRING "Frame height used by the firmware")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)

# Warnings for everything the project writes.
add_library(lrnav_warnings INTERFACE)
target_compile_options(lrnav_warnings INTERFACE -Wall -Wextra -Wshadow -Wconversion -Wno-sign-conversion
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

if(LRNAV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
