# Installation layout and the Debian package (CPack DEB) for amd64, arm64 and armhf.
# Install prefix /usr for the package; configuration under /etc/lrnav.
include(GNUInstallDirs)
# `make install` and CPack install what is built; they do not rebuild the whole tree first
# (the package test runs after the build).
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)

install(FILES ${PROJECT_SOURCE_DIR}/firmware/lrnav.service DESTINATION lib/systemd/system)
foreach(cfg lrnav.toml)
  if(EXISTS ${PROJECT_SOURCE_DIR}/firmware/${cfg})
    install(FILES ${PROJECT_SOURCE_DIR}/firmware/${cfg} DESTINATION /etc/lrnav)
  endif()
endforeach()
if(IS_DIRECTORY ${PROJECT_SOURCE_DIR}/firmware/calibration)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/firmware/calibration/ DESTINATION ${CMAKE_INSTALL_DATADIR}/lrnav/calibration)
endif()
if(IS_DIRECTORY ${PROJECT_SOURCE_DIR}/worlds)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/worlds/ DESTINATION ${CMAKE_INSTALL_DATADIR}/lrnav/worlds)
endif()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR} FILES_MATCHING PATTERN "*.md" PATTERN "*.png")
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME lrnav)
set(CPACK_PACKAGE_VENDOR "lrnav developers")
set(CPACK_PACKAGE_CONTACT "lrnav developers <lrnav@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Low-resolution vision corridor explorer for the Pioneer 3-AT")
set(CPACK_PACKAGE_DESCRIPTION "lrnav drives a Pioneer 3-AT down unknown indoor corridors using only 32x24 grey frames from one forward camera, with a sonar/vision safety layer. Runs as a systemd service.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS OFF)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libturbojpeg0 (>= 1:2.1), libstdc++6 (>= 12), adduser, systemd")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
  ${PROJECT_SOURCE_DIR}/packaging/debian/postinst
  ${PROJECT_SOURCE_DIR}/packaging/debian/prerm
  ${PROJECT_SOURCE_DIR}/packaging/debian/postrm)
# conffiles: the configuration files the package ships (kept on upgrade when edited).
if(EXISTS ${PROJECT_SOURCE_DIR}/firmware/lrnav.toml)
  file(WRITE ${PROJECT_BINARY_DIR}/debian/conffiles "/etc/lrnav/lrnav.toml\n")
  list(APPEND CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${PROJECT_BINARY_DIR}/debian/conffiles)
endif()
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
if(CMAKE_CROSSCOMPILING)
  if(CMAKE_SYSTEM_PROCESSOR STREQUAL "aarch64")
    set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE arm64)
  elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^arm")
    set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE armhf)
  endif()
endif()
include(CPack)
