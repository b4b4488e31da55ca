# lrnav_drv_can: hal::Base over SocketCAN for two CANopen CiA 402 drives, and a simulated
# drive pair on an in-process bus (issue 6).
add_library(lrnav_drv_can STATIC canopen.cpp can_base.cpp socketcan_bus.cpp sim_drive.cpp sim_bus.cpp sim_drive_runner.cpp)
target_link_libraries(lrnav_drv_can PUBLIC lrnav_hal lrnav_core lrnav_os PRIVATE lrnav_warnings)
set_property(GLOBAL APPEND PROPERTY LRNAV_DRIVER_LIBS lrnav_drv_can)
