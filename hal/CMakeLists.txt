# lrnav_hal: abstract interfaces between the controller and the hardware. No OS types.
add_library(lrnav_hal STATIC hal.cpp)
target_link_libraries(lrnav_hal PUBLIC lrnav_core PRIVATE lrnav_warnings)
target_compile_options(lrnav_hal PRIVATE -fno-exceptions -fno-rtti)
