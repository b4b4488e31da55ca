# `lrnav run` end to end: the real executable against the simulated Pioneer controller over
# loopback TCP, with the replay camera, a notification socket and the flight recorder.
lrnav_add_gtest(lrnav_run_tests SOURCES test_run_e2e.cpp run_harness.cpp
  LIBS lrnav_test_support lrnav_drv_p3at_sim lrnav_os lrnav_test_paths)
add_dependencies(lrnav_run_tests lrnav)

# Its parts: configuration mapping, replay and capture-thread cameras, flight records.
lrnav_add_gtest(lrnav_run_parts_tests SOURCES test_run_parts.cpp run_harness.cpp
  LIBS lrnav_firmware lrnav_test_paths)
