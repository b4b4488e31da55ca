# The LD_PRELOAD allocation counter (steady-state zero-allocation checks of whole programs).
# Not under emulation: LD_PRELOAD of a target library into qemu-user is not meaningful.
if(CMAKE_CROSSCOMPILING)
  return()
endif()
add_library(lrnav_alloc_count SHARED alloc_count.c)
target_compile_options(lrnav_alloc_count PRIVATE -O2 -Wall -Wextra)
add_executable(lrnav_alloc_probe alloc_probe.c)
add_test(NAME alloc_counter_self_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_counter.sh $<TARGET_FILE:lrnav_alloc_count> $<TARGET_FILE:lrnav_alloc_probe>)
