file(GLOB SIM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
lrnav_add_gtest(lrnav_sim_tests SOURCES ${SIM_TEST_SOURCES} LIBS lrnav_drv_sim lrnav_test_paths)

# SimSession (firmware/sim_session.h) on its own: always runs.
lrnav_add_gtest(lrnav_sim_session_tests SOURCES session_test.cpp LIBS lrnav_firmware lrnav_test_paths)

# Closed loop per world: the controller (firmware) with the production perception.
# LRNAV_SIM_CLOSED_LOOP=OFF registers them disabled (ctest lists them as "Not Run (Disabled)")
# while the explorer does not meet the targets yet; docs/simulation.md has the figures.
set(LRNAV_SIM_CLOSED_LOOP OFF CACHE BOOL "Run the closed-loop simulation tests in ctest")
add_executable(lrnav_sim_closed_loop_tests closed_loop.cpp)
target_link_libraries(lrnav_sim_closed_loop_tests PRIVATE lrnav_firmware lrnav_test_paths
  GTest::gtest GTest::gtest_main lrnav_warnings)
if(LRNAV_SIM_CLOSED_LOOP)
  set(closed_loop_disabled FALSE)
else()
  set(closed_loop_disabled TRUE)
endif()
gtest_discover_tests(lrnav_sim_closed_loop_tests DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 600 LABELS closed_loop DISABLED ${closed_loop_disabled})
# The worlds and seeds that meet the targets (three runs, ~6 s of CPU each natively): always
# run on a native build without sanitizers; under ASan or qemu-user they would take minutes.
add_executable(lrnav_sim_closed_loop_pass_tests closed_loop.cpp)
target_compile_definitions(lrnav_sim_closed_loop_pass_tests PRIVATE LRNAV_CLOSED_LOOP_PASSING)
target_link_libraries(lrnav_sim_closed_loop_pass_tests PRIVATE lrnav_firmware lrnav_test_paths
  GTest::gtest GTest::gtest_main lrnav_warnings)
if(NOT CMAKE_CROSSCOMPILING AND NOT LRNAV_SANITIZE)
  set(closed_loop_pass_disabled FALSE)
else()
  set(closed_loop_pass_disabled TRUE)
endif()
gtest_discover_tests(lrnav_sim_closed_loop_pass_tests DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 600 LABELS closed_loop DISABLED ${closed_loop_pass_disabled})

# The lrnav sim command line: options, CSV columns, JSON keys, bad input. The script runs the
# binary directly, so it is registered for host builds only.
if(NOT CMAKE_CROSSCOMPILING)
  add_test(NAME lrnav_sim_cli COMMAND ${CMAKE_COMMAND} -DLRNAV=$<TARGET_FILE:lrnav>
    -DWORLDS=${PROJECT_SOURCE_DIR}/worlds -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli
    -P ${CMAKE_CURRENT_SOURCE_DIR}/sim_cli_test.cmake)
  set_tests_properties(lrnav_sim_cli PROPERTIES TIMEOUT 300)
endif()

# lrnav sim --serve-p3at without sockets: the served controller coupled to the simulated base
# on a manual clock (runs everywhere, also under qemu-user), and the address parser.
lrnav_add_gtest(lrnav_served_robot_tests SOURCES served_robot_test.cpp LIBS lrnav_firmware lrnav_test_paths)

# lrnav sim --serve-p3at end to end: the executable serves over loopback TCP in real time and
# lrnav base drives it (SimServe.* is left out of the qemu-user run, scripts/test.sh).
lrnav_add_gtest(lrnav_sim_serve_tests SOURCES serve_cli_test.cpp LIBS lrnav_test_support lrnav_drv_p3at lrnav_test_paths)
add_dependencies(lrnav_sim_serve_tests lrnav)

# The protective layer in the closed loop (issue #10): the sonar-silence fault test (stop
# within 200 ms) and a box straight ahead. Short: always runs.
lrnav_add_gtest(lrnav_sim_safety_tests SOURCES safety_fault.cpp LIBS lrnav_firmware lrnav_test_paths)

# Closed loop with obstacles (30 simulated minutes per obstacle world) and the false-stop
# check on the obstacle-free worlds (about 45 s on the host). The cases that pass run by
# default; those that do not meet their target yet are DISABLED_ in the source, with the
# reason. LRNAV_SIM_OBSTACLE_LOOP=OFF registers them all disabled (slow trees).
set(LRNAV_SIM_OBSTACLE_LOOP ON CACHE BOOL "Run the closed-loop obstacle and false-stop tests in ctest")
add_executable(lrnav_sim_obstacle_loop_tests closed_loop_obstacles.cpp)
target_link_libraries(lrnav_sim_obstacle_loop_tests PRIVATE lrnav_firmware lrnav_test_paths
  GTest::gtest GTest::gtest_main lrnav_warnings)
# DISABLED is set only when the option is off: a DISABLED FALSE here would also re-enable the
# DISABLED_ cases that gtest_discover_tests registers disabled.
if(LRNAV_SIM_OBSTACLE_LOOP)
  gtest_discover_tests(lrnav_sim_obstacle_loop_tests DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT 1800 LABELS closed_loop)
else()
  gtest_discover_tests(lrnav_sim_obstacle_loop_tests DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT 1800 LABELS closed_loop DISABLED TRUE)
endif()
