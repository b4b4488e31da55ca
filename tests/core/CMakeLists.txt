file(GLOB CORE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
lrnav_add_gtest(lrnav_core_tests SOURCES ${CORE_TEST_SOURCES} LIBS lrnav_core lrnav_test_paths)
