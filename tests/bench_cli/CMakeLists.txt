# The `lrnav bench` command-line contract (runs under the emulator in cross builds).
string(REPLACE ";" " " LRNAV_BENCH_EMU "${CMAKE_CROSSCOMPILING_EMULATOR}")
add_test(NAME bench_cli_contract
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_bench_cli.sh "${LRNAV_BENCH_EMU} $<TARGET_FILE:lrnav>")
set_tests_properties(bench_cli_contract PROPERTIES TIMEOUT 300)
