# Helpers shared by test programs (tests/support/*.h).
add_library(lrnav_test_support STATIC command.cpp json_probe.cpp)
target_link_libraries(lrnav_test_support PUBLIC lrnav_test_paths lrnav_includes PRIVATE lrnav_warnings)
