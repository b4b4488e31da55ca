# Instruction budgets of the per-frame path under callgrind (x86-64 host builds only: the
# budgets are x86-64 instruction counts, and valgrind does not run under qemu-user).
if(CMAKE_CROSSCOMPILING OR NOT CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  return()
endif()
add_test(NAME instruction_budget
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_budget.sh $<TARGET_FILE:lrnav> ${CMAKE_CURRENT_SOURCE_DIR}/budgets.txt
          "${CMAKE_BUILD_TYPE}" ${LRNAV_SHARED_DIR}/datasets/corridor-renders/drive_00c)
set_tests_properties(instruction_budget PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
