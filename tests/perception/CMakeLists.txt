lrnav_add_gtest(lrnav_perception_tests SOURCES test_replay_cli.cpp test_accuracy.cpp test_eval_cli.cpp
  LIBS lrnav_firmware lrnav_test_paths)
