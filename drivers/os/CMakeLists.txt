# lrnav_os: small owners and wrappers of OS resources shared by the drivers and the firmware.
add_library(lrnav_os STATIC sd_notify.cpp flight_recorder.cpp)
target_link_libraries(lrnav_os PUBLIC lrnav_core lrnav_hal PRIVATE lrnav_warnings)
set_property(GLOBAL APPEND PROPERTY LRNAV_DRIVER_LIBS lrnav_os)
