# Host tests of the V4L2 driver against a fake syscall layer (no kernel, no camera).
file(GLOB V4L2_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
lrnav_add_gtest(lrnav_v4l2_tests SOURCES ${V4L2_TEST_SOURCES}
  LIBS lrnav_drv_v4l2 lrnav_firmware lrnav_test_paths PkgConfig::TURBOJPEG)
