# Tests in a virtual machine (tests/vm/run-vm.sh): Debian's kernel under qemu with an
# initramfs built at test time. vm_v4l2 captures from the kernel's vivid driver.
add_executable(lrnav_v4l2_vm_check v4l2_vm_check.cpp)
target_link_libraries(lrnav_v4l2_vm_check PRIVATE lrnav_drv_v4l2 lrnav_warnings)

# The VM is x86-64 (qemu TCG): the test binaries must be host x86-64 builds.
if(CMAKE_CROSSCOMPILING OR NOT CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  return()
endif()
set(LRNAV_VM_CACHE ${PROJECT_BINARY_DIR}/vm-cache CACHE PATH "Where the VM tests keep the downloaded kernel")
add_test(NAME vm_v4l2
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run-vm.sh
    --cache ${LRNAV_VM_CACHE} --work ${CMAKE_CURRENT_BINARY_DIR}/vm_v4l2
    --module vivid
    --bin $<TARGET_FILE:lrnav_v4l2_vm_check> --bin $<TARGET_FILE:lrnav>
    --script ${CMAKE_CURRENT_SOURCE_DIR}/v4l2-test.sh
    --timeout 150)
set_tests_properties(vm_v4l2 PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 240 RUN_SERIAL TRUE)
