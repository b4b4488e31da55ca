lrnav_add_gtest(lrnav_drivers_file_tests SOURCES test_image_file.cpp test_frame_dir.cpp
  LIBS lrnav_drv_file lrnav_core lrnav_hal PkgConfig::TURBOJPEG lrnav_test_paths)
