# Static checks: clang-tidy over core/ (rules in docs/reliability.md).
if(NOT CMAKE_CROSSCOMPILING)
  add_test(NAME clang_tidy_core COMMAND ${PROJECT_SOURCE_DIR}/scripts/tidy.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(clang_tidy_core PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
endif()
