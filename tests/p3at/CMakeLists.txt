lrnav_add_gtest(lrnav_p3at_tests
  SOURCES test_protocol.cpp test_sip.cpp test_odometry_integrator.cpp test_port_spec.cpp test_sim_controller.cpp
          test_driver_sim.cpp
  LIBS lrnav_drv_p3at lrnav_drv_p3at_sim lrnav_test_paths)

# `lrnav base` end to end: the real executable against the simulated controller.
lrnav_add_gtest(lrnav_cmd_base_tests SOURCES test_cmd_base.cpp LIBS lrnav_drv_p3at_sim lrnav_test_paths)
add_dependencies(lrnav_cmd_base_tests lrnav)
target_compile_definitions(lrnav_cmd_base_tests PRIVATE LRNAV_EXE="$<TARGET_FILE:lrnav>")
