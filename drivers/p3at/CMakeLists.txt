# lrnav_drv_p3at: hal::Base for the Pioneer 3-AT over serial or TCP (issue 6).
add_library(lrnav_drv_p3at STATIC protocol.cpp sip.cpp odometry_integrator.cpp port_spec.cpp transport.cpp p3at_base.cpp)
target_link_libraries(lrnav_drv_p3at PUBLIC lrnav_hal lrnav_core lrnav_os PRIVATE lrnav_warnings)
set_property(GLOBAL APPEND PROPERTY LRNAV_DRIVER_LIBS lrnav_drv_p3at)
