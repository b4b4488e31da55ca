# lrnav_benchmarks: Google Benchmark, one file per area, all in one executable.
if(LRNAV_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB LRNAV_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  add_executable(lrnav_benchmarks ${LRNAV_BENCH_SOURCES})
  get_property(LRNAV_DRIVER_LIBS GLOBAL PROPERTY LRNAV_DRIVER_LIBS)
  target_link_libraries(lrnav_benchmarks PRIVATE lrnav_core lrnav_hal ${LRNAV_DRIVER_LIBS} PkgConfig::TURBOJPEG
    benchmark::benchmark_main lrnav_warnings)
endif()
