# lrnav_drv_file: image files (PGM/PPM, JPEG) and a hal::Camera that replays a folder of them.
add_library(lrnav_drv_file STATIC image_file.cpp frame_dir.cpp file_camera.cpp)
target_link_libraries(lrnav_drv_file PUBLIC lrnav_core lrnav_hal PRIVATE PkgConfig::TURBOJPEG lrnav_warnings)
set_property(GLOBAL APPEND PROPERTY LRNAV_DRIVER_LIBS lrnav_drv_file)
