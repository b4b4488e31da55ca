lrnav_add_gtest(lrnav_can_tests SOURCES test_canopen.cpp test_can_base.cpp LIBS lrnav_drv_can)

# SocketCAN in a VM (tests/vm/run-vm.sh, the camera issue's harness): the kernel's vcan with
# simulated CiA 402 drives, candump/cansend from can-utils in the log.
add_executable(lrnav_can_vm_check vm/can_vm_check.cpp)
target_link_libraries(lrnav_can_vm_check PRIVATE lrnav_drv_can lrnav_warnings)
add_executable(lrnav_can_sim_drives vm/can_sim_drives.cpp)
target_link_libraries(lrnav_can_sim_drives PRIVATE lrnav_drv_can lrnav_warnings)
find_package(Threads REQUIRED)
target_link_libraries(lrnav_can_vm_check PRIVATE Threads::Threads)

set(run_vm ${PROJECT_SOURCE_DIR}/tests/vm/run-vm.sh)
if(EXISTS ${run_vm} AND NOT CMAKE_CROSSCOMPILING AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  set(LRNAV_VM_CACHE ${PROJECT_BINARY_DIR}/vm-cache CACHE PATH "Where the VM tests keep the downloaded kernel")
  find_program(LRNAV_CANDUMP candump)
  find_program(LRNAV_CANSEND cansend)
  if(LRNAV_CANDUMP AND LRNAV_CANSEND)
    add_test(NAME vm_can
      COMMAND bash ${run_vm}
        --cache ${LRNAV_VM_CACHE} --work ${CMAKE_CURRENT_BINARY_DIR}/vm_can
        --module vcan --module can-raw
        --bin $<TARGET_FILE:lrnav_can_vm_check> --bin $<TARGET_FILE:lrnav_can_sim_drives> --bin $<TARGET_FILE:lrnav>
        --bin ${LRNAV_CANDUMP} --bin ${LRNAV_CANSEND}
        --script ${CMAKE_CURRENT_SOURCE_DIR}/vm/can-test.sh
        --timeout 200)
  else()
    add_test(NAME vm_can COMMAND sh -c "echo 'SKIP: candump/cansend not found (install the Debian package can-utils)'; exit 77")
  endif()
  set_tests_properties(vm_can PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 RUN_SERIAL TRUE)
endif()
