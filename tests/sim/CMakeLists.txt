file(GLOB SIM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
lrnav_add_gtest(lrnav_sim_tests SOURCES ${SIM_TEST_SOURCES} LIBS lrnav_drv_sim lrnav_test_paths)
