# libFuzzer targets, one per parser of outside bytes (tests/fuzz/fuzz_<name>.cpp), built only
# in the `fuzz` preset (clang, ASan + UBSan, coverage instrumentation everywhere).
# Each target gets a ctest test that runs it for LRNAV_FUZZ_RUNS executions from its seed
# corpus (tests/fuzz/corpus/<name>/) with its dictionary (tests/fuzz/<name>.dict) if present.
if(NOT LRNAV_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "LRNAV_FUZZ needs clang (use the fuzz preset)")
endif()
set(LRNAV_FUZZ_RUNS 100000 CACHE STRING "Executions per fuzz target in the ctest run")

# lrnav_add_fuzzer(<name> [MAX_LEN n] LIBS ...): tests/fuzz/fuzz_<name>.cpp -> fuzz_<name>
function(lrnav_add_fuzzer name)
  cmake_parse_arguments(F "" "MAX_LEN" "LIBS" ${ARGN})
  if(NOT F_MAX_LEN)
    set(F_MAX_LEN 8192)
  endif()
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${F_LIBS} lrnav_includes)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set(work ${CMAKE_CURRENT_BINARY_DIR}/work_${name})
  set(args -runs=${LRNAV_FUZZ_RUNS} -max_len=${F_MAX_LEN} -print_final_stats=1 -artifact_prefix=${work}/)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.dict)
    list(APPEND args -dict=${CMAKE_CURRENT_SOURCE_DIR}/${name}.dict)
  endif()
  # The seed corpus is read-only; new inputs go to a scratch corpus in the build dir.
  # The options are joined with spaces: a CMake list inside the sh -c string would join them
  # with ';', and sh would then run the fuzzer with -runs only (no corpus, dictionary,
  # -max_len or artifact folder), which is what happened until session 3.
  list(JOIN args " " args_line)
  add_test(NAME fuzz_${name}
    COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=0
            sh -c "mkdir -p ${work}/corpus && exec $<TARGET_FILE:fuzz_${name}> ${args_line} ${work}/corpus ${corpus}")
  set_tests_properties(fuzz_${name} PROPERTIES TIMEOUT 1800 LABELS fuzz)
  add_dependencies(lrnav_fuzzers fuzz_${name})
endfunction()

add_custom_target(lrnav_fuzzers)
lrnav_add_fuzzer(flight_record LIBS lrnav_core)

# Targets of the other parsers are added as their drivers land (see docs/reliability.md).
file(GLOB extra_fuzz_cmake ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f IN LISTS extra_fuzz_cmake)
  include(${f})
endforeach()
