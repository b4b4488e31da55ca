lrnav_add_gtest(lrnav_p3at_tests
  SOURCES test_protocol.cpp test_sip.cpp test_odometry_integrator.cpp test_port_spec.cpp test_sim_controller.cpp
          test_driver_sim.cpp
  LIBS lrnav_drv_p3at lrnav_drv_p3at_sim lrnav_test_paths)
