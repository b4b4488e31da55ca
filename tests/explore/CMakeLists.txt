# Scheduler, exploration state machine and controller tests (issue #4).
lrnav_add_gtest(lrnav_explore_tests
  SOURCES test_scheduler.cpp test_explorer.cpp
  LIBS lrnav_core lrnav_test_paths)
