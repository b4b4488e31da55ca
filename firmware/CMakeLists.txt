# lrnav: the one executable. Wiring, configuration, signals; the only place that names
# concrete drivers. Every firmware/*.cpp is part of it (cmd_<name>.cpp per subcommand);
# firmware_lib holds everything but main() so tests can call the commands directly.
file(GLOB LRNAV_FW_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/report/*.cpp)
list(REMOVE_ITEM LRNAV_FW_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(lrnav_firmware STATIC ${LRNAV_FW_SOURCES})
target_link_libraries(lrnav_firmware PUBLIC lrnav_core lrnav_hal PRIVATE lrnav_warnings)
# Every driver library present is linked in.
get_property(LRNAV_DRIVER_LIBS GLOBAL PROPERTY LRNAV_DRIVER_LIBS)
target_link_libraries(lrnav_firmware PUBLIC ${LRNAV_DRIVER_LIBS} PkgConfig::TOMLPP)
# lrnav report reads JPEG frames for its frame strip.
target_link_libraries(lrnav_firmware PRIVATE PkgConfig::TURBOJPEG)
target_compile_definitions(lrnav_firmware PRIVATE LRNAV_VERSION="${PROJECT_VERSION}")

add_executable(lrnav main.cpp)
target_link_libraries(lrnav PRIVATE lrnav_firmware lrnav_warnings)
target_compile_definitions(lrnav PRIVATE LRNAV_VERSION="${PROJECT_VERSION}")
install(TARGETS lrnav RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
