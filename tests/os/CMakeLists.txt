lrnav_add_gtest(lrnav_os_tests SOURCES test_sd_notify.cpp LIBS lrnav_os)
