# Cross-compilation for 64-bit ARM boards (Cortex-A53 class: Raspberry Pi 3/4 in 64-bit mode,
# Rockchip RK3328, Allwinner H5...). Debian's cross compiler and multiarch libraries:
#   dpkg --add-architecture arm64 && apt-get update
#   apt-get install g++-aarch64-linux-gnu qemu-user libturbojpeg0-dev:arm64 libgtest-dev:arm64 ...
# ctest runs the cross-built tests under qemu-aarch64 (CMAKE_CROSSCOMPILING_EMULATOR).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(LRNAV_TRIPLE aarch64-linux-gnu)
set(CMAKE_C_COMPILER ${LRNAV_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${LRNAV_TRIPLE}-g++)
set(CMAKE_C_FLAGS_INIT "-mcpu=cortex-a53")
set(CMAKE_CXX_FLAGS_INIT "-mcpu=cortex-a53")
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64;-L;/usr/${LRNAV_TRIPLE})
include(${CMAKE_CURRENT_LIST_DIR}/debian-multiarch.cmake)
