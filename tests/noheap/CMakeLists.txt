# No heap on the per-frame path (issue 2, "Must show"). The test binary
#  - replaces global operator new/delete with counting versions,
#  - wraps malloc/calloc/realloc at link time (--wrap) to count direct C allocations,
#  - builds the core sources once more with EIGEN_RUNTIME_NO_MALLOC (instead of lrnav_core's
#    compile-time EIGEN_NO_MALLOC, which cannot be switched on and off) and with assertions
#    enabled, so that Eigen::internal::set_is_malloc_allowed(false) around the path makes any
#    Eigen heap allocation abort the test.
file(GLOB NOHEAP_CORE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/core/*.cpp ${PROJECT_SOURCE_DIR}/core/*/*.cpp)
add_library(lrnav_core_rtmalloc OBJECT ${NOHEAP_CORE_SOURCES})
target_link_libraries(lrnav_core_rtmalloc PUBLIC Eigen3::Eigen lrnav_includes PRIVATE lrnav_warnings)
target_compile_definitions(lrnav_core_rtmalloc PUBLIC EIGEN_RUNTIME_NO_MALLOC)
target_compile_options(lrnav_core_rtmalloc PRIVATE -fno-exceptions -fno-rtti -UNDEBUG)

add_executable(lrnav_no_heap_test test_no_heap.cpp)
target_compile_options(lrnav_no_heap_test PRIVATE -UNDEBUG)
target_link_libraries(lrnav_no_heap_test PRIVATE lrnav_core_rtmalloc lrnav_test_paths
  GTest::gtest GTest::gtest_main lrnav_warnings)
target_link_options(lrnav_no_heap_test PRIVATE -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc)
gtest_discover_tests(lrnav_no_heap_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
