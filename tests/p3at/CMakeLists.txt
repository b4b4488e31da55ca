lrnav_add_gtest(lrnav_p3at_tests
  SOURCES test_protocol.cpp test_sip.cpp test_odometry_integrator.cpp test_port_spec.cpp test_sim_controller.cpp
          test_driver_sim.cpp
  LIBS lrnav_drv_p3at lrnav_drv_p3at_sim lrnav_test_paths)

# `lrnav base` end to end: the real executable against the simulated controller.
lrnav_add_gtest(lrnav_cmd_base_tests SOURCES test_cmd_base.cpp LIBS lrnav_test_support lrnav_drv_p3at_sim lrnav_test_paths)
add_dependencies(lrnav_cmd_base_tests lrnav)

# No heap after connecting: the drivers' steady state under the LD_PRELOAD counter.
add_executable(lrnav_base_alloc_probe base_alloc_probe.cpp)
target_link_libraries(lrnav_base_alloc_probe PRIVATE lrnav_drv_p3at_sim lrnav_drv_can lrnav_warnings)
if(TARGET lrnav_alloc_count)
  foreach(m IN ITEMS "p3at;1;3" "can;400;4000")
    list(GET m 0 mode)
    list(GET m 1 short)
    list(GET m 2 long)
    add_test(NAME base_no_heap_after_connect_${mode}
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_alloc.sh $<TARGET_FILE:lrnav_alloc_count>
              $<TARGET_FILE:lrnav_base_alloc_probe> ${mode} ${short} ${long})
    set_tests_properties(base_no_heap_after_connect_${mode} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 60)
  endforeach()
endif()
