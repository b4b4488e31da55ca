lrnav_add_gtest(lrnav_can_tests SOURCES test_canopen.cpp test_can_base.cpp LIBS lrnav_drv_can)
