# lrnav_drv_v4l2: hal::Camera over Video4Linux2 (memory-mapped streaming, GREY/YUYV/MJPEG).
add_library(lrnav_drv_v4l2 STATIC
  memory_mapping.cpp
  errno_status.cpp
  fourcc.cpp
  kernel_v4l2_device.cpp
  device_offer.cpp
  format_choice.cpp
  jpeg_scale.cpp
  mjpeg_decoder.cpp
  frame_extractor.cpp
  backoff.cpp
  v4l2_camera.cpp
  monotonic_clock.cpp)
target_link_libraries(lrnav_drv_v4l2 PUBLIC lrnav_hal lrnav_core PRIVATE PkgConfig::TURBOJPEG lrnav_warnings)
set_property(GLOBAL APPEND PROPERTY LRNAV_DRIVER_LIBS lrnav_drv_v4l2)
