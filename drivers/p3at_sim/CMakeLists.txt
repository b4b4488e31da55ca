# lrnav_drv_p3at_sim: a simulated Pioneer 3-AT controller served over a pty or TCP (issue 6).
add_library(lrnav_drv_p3at_sim STATIC sim_controller.cpp sim_server.cpp)
target_link_libraries(lrnav_drv_p3at_sim PUBLIC lrnav_drv_p3at lrnav_hal lrnav_os PRIVATE lrnav_warnings)
find_package(Threads REQUIRED)
target_link_libraries(lrnav_drv_p3at_sim PUBLIC Threads::Threads)
set_property(GLOBAL APPEND PROPERTY LRNAV_DRIVER_LIBS lrnav_drv_p3at_sim)
