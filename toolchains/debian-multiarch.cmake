# Shared part of the Debian cross toolchains: find the target's libraries and headers in
# Debian's multiarch locations (/usr/lib/<triple>, /usr/include/<triple>) and headers that are
# architecture-independent (Eigen, toml++) in /usr/include; never run host programs' libraries.
set(CMAKE_LIBRARY_ARCHITECTURE ${LRNAV_TRIPLE})
set(CMAKE_FIND_ROOT_PATH /usr/${LRNAV_TRIPLE} /usr/lib/${LRNAV_TRIPLE} /usr)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
# pkg-config: the target's .pc files first, then the architecture-independent ones.
set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/${LRNAV_TRIPLE}/pkgconfig:/usr/share/pkgconfig)
set(ENV{PKG_CONFIG_PATH} "")
set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE_FROM_TOOLCHAIN ON)
