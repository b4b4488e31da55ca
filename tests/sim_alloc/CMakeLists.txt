# Steady-state zero allocation of the whole controller (`lrnav sim`), by the LD_PRELOAD counter
# of tests/alloc (host builds only, like the counter).
if(CMAKE_CROSSCOMPILING)
  return()
endif()
add_test(NAME sim_steady_state_allocations
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_sim_alloc.sh $<TARGET_FILE:lrnav> $<TARGET_FILE:lrnav_alloc_count>)
set_tests_properties(sim_steady_state_allocations PROPERTIES TIMEOUT 300)
