# Junction classification: peak finding on synthetic curves, unwrapping, the command's bad
# input, and the targets on the shared render set (skipped when it is absent).
lrnav_add_gtest(lrnav_junction_tests SOURCES test_junction_classifier.cpp test_omni_unwrap.cpp
  LIBS lrnav_core)
lrnav_add_gtest(lrnav_junction_accuracy SOURCES test_junction_accuracy.cpp test_junction_cli.cpp
  LIBS lrnav_firmware lrnav_test_paths)
