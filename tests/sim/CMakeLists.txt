file(GLOB SIM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
lrnav_add_gtest(lrnav_sim_tests SOURCES ${SIM_TEST_SOURCES} LIBS lrnav_drv_sim lrnav_test_paths)

# SimSession (firmware/sim_session.h) on its own: always runs.
lrnav_add_gtest(lrnav_sim_session_tests SOURCES session_test.cpp LIBS lrnav_firmware lrnav_test_paths)

# A closed-loop test program: one source, the controller (firmware) with the production
# perception; its gtest cases registered under the label closed_loop, disabled when ENABLED is
# false (ctest lists them as "Not Run (Disabled)").
function(lrnav_closed_loop_tests name source timeout enabled)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE lrnav_firmware lrnav_test_paths GTest::gtest GTest::gtest_main lrnav_warnings)
  if(enabled)
    set(props PROPERTIES TIMEOUT ${timeout} LABELS closed_loop)
  else()
    set(props PROPERTIES TIMEOUT ${timeout} LABELS closed_loop DISABLED TRUE)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 ${props})
endfunction()

# Closed loop per world. LRNAV_SIM_CLOSED_LOOP=OFF registers the worlds that do not meet the
# targets yet disabled; docs/simulation.md has the figures.
set(LRNAV_SIM_CLOSED_LOOP OFF CACHE BOOL "Run the closed-loop simulation tests in ctest")
lrnav_closed_loop_tests(lrnav_sim_closed_loop_tests closed_loop.cpp 600 ${LRNAV_SIM_CLOSED_LOOP})
# The worlds and seeds that meet the targets (~6 s of CPU each natively): always run on a
# native build without sanitizers; under ASan or qemu-user they would take minutes.
if(NOT CMAKE_CROSSCOMPILING AND NOT LRNAV_SANITIZE)
  set(closed_loop_pass_enabled TRUE)
else()
  set(closed_loop_pass_enabled FALSE)
endif()
lrnav_closed_loop_tests(lrnav_sim_closed_loop_pass_tests closed_loop.cpp 600 ${closed_loop_pass_enabled})
target_compile_definitions(lrnav_sim_closed_loop_pass_tests PRIVATE LRNAV_CLOSED_LOOP_PASSING)

# The lrnav sim command line: options, CSV columns, JSON keys, bad input. The script runs the
# binary directly, so it is registered for host builds only.
if(NOT CMAKE_CROSSCOMPILING)
  add_test(NAME lrnav_sim_cli COMMAND ${CMAKE_COMMAND} -DLRNAV=$<TARGET_FILE:lrnav>
    -DWORLDS=${PROJECT_SOURCE_DIR}/worlds -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli
    -DCONFIG=${PROJECT_SOURCE_DIR}/firmware/lrnav.toml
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
# DISABLED is set only when the option is off (inside the function): a DISABLED FALSE would
# also re-enable the DISABLED_ cases that gtest_discover_tests registers disabled.
lrnav_closed_loop_tests(lrnav_sim_obstacle_loop_tests closed_loop_obstacles.cpp 1800 ${LRNAV_SIM_OBSTACLE_LOOP})
