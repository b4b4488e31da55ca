# Cross-compilation for 32-bit ARM boards with hard float (Cortex-A7 class: Raspberry Pi 2,
# Allwinner H3, i.MX6UL...). Debian's cross compiler and multiarch libraries:
#   dpkg --add-architecture armhf && apt-get update
#   apt-get install g++-arm-linux-gnueabihf qemu-user libturbojpeg0-dev:armhf ...
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR armv7l)
set(LRNAV_TRIPLE arm-linux-gnueabihf)
set(CMAKE_C_COMPILER ${LRNAV_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${LRNAV_TRIPLE}-g++)
set(CMAKE_C_FLAGS_INIT "-mcpu=cortex-a7 -mfpu=neon-vfpv4 -mfloat-abi=hard")
set(CMAKE_CXX_FLAGS_INIT "-mcpu=cortex-a7 -mfpu=neon-vfpv4 -mfloat-abi=hard")
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-arm;-L;/usr/${LRNAV_TRIPLE})
include(${CMAKE_CURRENT_LIST_DIR}/debian-multiarch.cmake)
