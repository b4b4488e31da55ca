# lrnav_core: algorithms and state. Eigen only; no OS headers, no exceptions, no RTTI,
# no heap on the per-frame path (EIGEN_NO_MALLOC makes any Eigen allocation an error).
file(GLOB LRNAV_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cpp)
add_library(lrnav_core STATIC ${LRNAV_CORE_SOURCES})
target_link_libraries(lrnav_core PUBLIC Eigen3::Eigen lrnav_includes PRIVATE lrnav_warnings)
# -fno-math-errno: std::sqrt becomes the sqrtss / sqrtps / fsqrt instruction alone (the result is the
# same correctly rounded root; only errno, which core never reads, is no longer set for a
# negative argument), and four-lane roots can be vectorised.
target_compile_options(lrnav_core PRIVATE -fno-exceptions -fno-rtti -fno-math-errno)
target_compile_definitions(lrnav_core PUBLIC EIGEN_NO_MALLOC EIGEN_NO_DEBUG_BOUNDS=0)

# Fail the build when a core file includes an OS or driver header, or throws.
add_custom_target(lrnav_core_purity ALL
  COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_CURRENT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/check_core_purity.cmake
  COMMENT "Checking core/ for OS headers, exceptions and RTTI" VERBATIM)
add_dependencies(lrnav_core lrnav_core_purity)
