# Google Benchmark: one file per area, one executable.
if(LRNAV_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  add_executable(lrnav_benchmarks ${BENCH_SOURCES})
  target_link_libraries(lrnav_benchmarks PRIVATE lrnav_core lrnav_hal benchmark::benchmark_main lrnav_warnings)
endif()
