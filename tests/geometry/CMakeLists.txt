# Three-line corridor model: line fitting and homography against hand-computed cases, and
# the targets on the shared drive sets (skipped when absent).
file(GLOB GEOMETRY_UNIT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_corridor_*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/test_floor_*.cpp)
if(GEOMETRY_UNIT_SOURCES)
  lrnav_add_gtest(lrnav_geometry_tests SOURCES ${GEOMETRY_UNIT_SOURCES} LIBS lrnav_core)
endif()
lrnav_add_gtest(lrnav_geometry_accuracy SOURCES test_geometry_accuracy.cpp LIBS lrnav_firmware lrnav_test_paths)
