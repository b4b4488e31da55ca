# Scheduler, exploration state machine and controller tests (issue #4).
lrnav_add_gtest(lrnav_explore_tests
  SOURCES test_scheduler.cpp test_explorer.cpp
  LIBS lrnav_core lrnav_test_paths)

lrnav_add_gtest(lrnav_controller_tests
  SOURCES test_controller.cpp alloc_counter.cpp
  LIBS lrnav_firmware lrnav_test_paths)

# Closed loop with the simulator (drivers/sim) when it is in the build.
if(TARGET lrnav_drv_sim)
  add_library(lrnav_explore_simloop STATIC sim_loop.cpp)
  target_link_libraries(lrnav_explore_simloop PUBLIC lrnav_firmware lrnav_drv_sim PRIVATE lrnav_warnings)
  add_executable(explore_loop explore_loop_main.cpp)
  target_link_libraries(explore_loop PRIVATE lrnav_explore_simloop lrnav_warnings)
  # Open-loop distance-to-end evaluation at the controller's frame rate (distance_drive.h).
  add_library(lrnav_distance_drive STATIC distance_drive.cpp)
  target_link_libraries(lrnav_distance_drive PUBLIC lrnav_firmware lrnav_drv_sim PRIVATE lrnav_warnings)
  add_executable(distance_drive distance_drive_main.cpp)
  target_link_libraries(distance_drive PRIVATE lrnav_distance_drive lrnav_warnings)
  lrnav_add_gtest(lrnav_explore_loop_tests
    SOURCES test_closed_loop_truth.cpp
    LIBS lrnav_explore_simloop lrnav_test_paths)
endif()
