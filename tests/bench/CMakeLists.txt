# Google Benchmark of every stage of the per-frame path, the drivers and the simulator: one
# executable, lrnav_benchmarks, built from all tests/bench/*.cpp (one file per area). Run it
# on an idle core, e.g.
#   taskset -c 1 build/<dir>/tests/bench/lrnav_benchmarks --benchmark_min_time=0.5
# docs/performance.md and docs/simulation.md record the figures.
if(LRNAV_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB LRNAV_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  add_executable(lrnav_benchmarks ${LRNAV_BENCH_SOURCES})
  get_property(LRNAV_DRIVER_LIBS GLOBAL PROPERTY LRNAV_DRIVER_LIBS)
  # Closed-loop benchmarks run the firmware's controller (firmware/sim_session.h).
  target_link_libraries(lrnav_benchmarks PRIVATE lrnav_core lrnav_hal ${LRNAV_DRIVER_LIBS} lrnav_firmware
    PkgConfig::TURBOJPEG lrnav_test_paths benchmark::benchmark_main lrnav_warnings)
endif()
