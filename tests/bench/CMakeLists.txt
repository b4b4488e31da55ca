# lrnav_benchmarks: every tests/bench/*.cpp (one file per area) in one Google Benchmark binary.
if(LRNAV_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  get_property(LRNAV_DRIVER_LIBS GLOBAL PROPERTY LRNAV_DRIVER_LIBS)
  add_executable(lrnav_benchmarks ${BENCH_SOURCES})
  target_link_libraries(lrnav_benchmarks PRIVATE lrnav_core lrnav_hal ${LRNAV_DRIVER_LIBS}
    lrnav_test_paths benchmark::benchmark_main lrnav_warnings)
  # Closed-loop benchmarks run the firmware's controller (firmware/sim_session.h).
  target_link_libraries(lrnav_benchmarks PRIVATE lrnav_firmware)
endif()
