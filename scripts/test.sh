#!/usr/bin/env bash
# Quick start, part 2 (= CI, what .ci/run runs): install what is missing, build everything,
# run every test:
#   1. the aarch64 cross build and its suite under qemu-aarch64 (all but the real-time and
#      the 30-minute closed-loop tests, which run natively); the armhf build;
#   2. the fuzz targets (clang + libFuzzer, ASan + UBSan), each for LRNAV_FUZZ_RUNS (100 000)
#      executions from its checked-in seed corpus;
#   3. a plain RelWithDebInfo host tree with only the programs of the tests that cannot run
#      under a sanitizer (callgrind instruction budgets, LD_PRELOAD allocation counters, the
#      VM tests, the bench contract, the passing closed-loop worlds) and those tests;
#   4. a ThreadSanitizer tree with the tests that start threads (docs/reliability.md);
#   5. the host suite: the whole suite under AddressSanitizer + UndefinedBehaviorSanitizer
#      (-O1 -g) except the tests of step 3.
# LRNAV_CI_SANITIZERS=0 replaces steps 2-5 by one plain RelWithDebInfo tree with the whole suite
# (quicker, for a local check; CI runs the default, 1).
# The trees that are only for CI use line tables (-g1), not full debug information: the code is
# the same, sanitizer reports still name file and line, and the builds are about a third faster.
# Each step's time is printed; the output ends with ctest's summary of the host suite.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh test
scripts/install-deps.sh cross

t_all=$SECONDS
steps=()
t_step=$SECONDS
step_done() {  # step_done NAME: records the time since the previous step
  steps+=("$(printf '%-34s %4d s' "$1" $((SECONDS - t_step)))")
  t_step=$SECONDS
}
failed=()

# LRNAV_CI_SKIP_CROSS=1 leaves out the two cross builds (a quicker local run; CI runs them).
if [ "${LRNAV_CI_SKIP_CROSS:-0}" != 1 ]; then
echo "== aarch64 cross build, tests under qemu-aarch64"
cmake --preset aarch64 >/dev/null
cmake --build --preset aarch64
step_done "aarch64 build"
log=build/aarch64/ctest.log
# Under qemu-user the tests that talk to the simulated Pioneer over a pty or TCP in real time
# (and the end-to-end commands built on them) miss their deadlines or hang: they run in the
# native suite below; everything else (algorithms, parsers, state machines, CAN, camera
# fakes, simulator, report) runs here. Death tests fork, and a forked child of qemu-user can
# deadlock on qemu's own threads: they too run natively only. The 30-minute closed loops
# (label closed_loop: obstacle worlds, false stops) take minutes each under emulation and
# test the controller's logic, not the target's code generation: they run natively (the ASan
# suite and the plain tree below).
realtime='^Links/DriverSim|^SimServe\.|^Tcp/DriverTcpOnly|^BaseFactory\.Tcp|^CmdBase|^Run\.|^ThreadedCamera|base_no_heap_after_connect|DeathTest'
ctest --preset aarch64 -E "$realtime" -LE closed_loop >"$log" 2>&1 || { cat "$log"; echo "aarch64 tests failed"; exit 1; }
grep -E "tests passed|tests failed out of|Total Test time" "$log"
step_done "aarch64 suite (qemu-aarch64)"

echo "== armhf cross build"
cmake --preset armhf >/dev/null
cmake --build --preset armhf --target lrnav
step_done "armhf build (lrnav)"
fi

# The sanitizer and fuzz steps (2-5 below); with LRNAV_CI_SANITIZERS=0 the host step is one
# plain tree with the whole suite (the fuzz corpora and regression inputs are replayed there
# too, tests/fuzz_replay).
if [ "${LRNAV_CI_SANITIZERS:-1}" = 1 ]; then
  echo "== fuzz targets (clang, libFuzzer, ASan + UBSan)"
  cmake --preset fuzz >/dev/null
  cmake --build --preset fuzz
  step_done "fuzz build"
  log=build/fuzz/ctest.log
  ctest --preset fuzz >"$log" 2>&1 || failed+=("fuzz")
  # One line per target: executions, coverage, corpus, speed (libFuzzer's final stats).
  for f in build/fuzz/Testing/Temporary/LastTest.log; do
    awk '/^[0-9]+\/[0-9]+ Test:/ { name = $3 }
         /stat::number_of_executed_units/ { runs = $2 }
         /stat::average_exec_per_sec/ { eps = $2 }
         /^Done [0-9]+ runs/ { done = $0 }
         /#[0-9]+[ \t]+DONE/ { cov = $0; sub(/.*cov: /, "", cov); sub(/ ft:.*/, "", cov); corp = $0; sub(/.*corp: /, "", corp); sub(/ .*/, "", corp) }
         /^Test (Passed|Failed)/ || /\*\*\*Failed/ { if (name != "") printf "  %-26s runs %9s  %6s exec/s  cov %5s  corpus %s\n", name, runs, eps, cov, corp; name = "" }' "$f"
  done
  grep -E "tests passed|tests failed out of" "$log" | tail -n 1
  [ "${failed[*]-}" != "fuzz" ] || { grep -aE "ERROR|SUMMARY|crash-|leak-|timeout-" "$log" | head -n 40; }
  step_done "fuzz runs (100000 each)"

  echo "== plain host tree: the tests that cannot run under a sanitizer"
  # Callgrind budgets are for the uninstrumented build; the LD_PRELOAD allocation counters
  # cannot sit beside ASan's allocator; the VM tests boot a kernel under TCG with the binaries
  # copied into its initramfs (no sanitizer runtime there, and too slow with one); the bench
  # contract is about the shipped binary. (The package test runs in the host suite: CPack builds
  # the whole tree first.)
  cmake --preset ci-plain >/dev/null
  cmake --build --preset ci-plain --target lrnav lrnav_benchmarks lrnav_alloc_count lrnav_alloc_probe \
    lrnav_base_alloc_probe lrnav_v4l2_vm_check lrnav_can_vm_check lrnav_can_sim_drives \
    lrnav_sim_closed_loop_pass_tests
  step_done "plain build (lrnav, benchmarks)"
  # Passing/ClosedLoop: the worlds that meet issue 4's targets, 30 simulated minutes each
  # (registered disabled under sanitizers, where a run takes minutes).
  plain='^(instruction_budget|alloc_counter_self_test|sim_steady_state_allocations|base_no_heap_after_connect_.*|vm_v4l2|vm_can|bench_cli_contract|Passing/ClosedLoop\..*)$'
  log=build/ci-plain/ctest.log
  ctest --preset ci-plain -R "$plain" >"$log" 2>&1 || { cat "$log"; failed+=("plain"); }
  grep -E "^ *[0-9]+/[0-9]+ Test" "$log" || true
  grep -E "tests passed|tests failed out of" "$log" | tail -n 1
  # What the VM tests saw (formats captured from vivid, recovery after the module was
  # removed, CAN traffic): ctest keeps passing tests' output only in its log files.
  for console in build/ci-plain/tests/vm/*/console.log build/ci-plain/tests/can/*/console.log; do
    [ -f "$console" ] || continue
    echo "== VM log: $console (checks)"
    grep -aE "CHECK|LRNAV_VM_RESULT|format|recover|candump|vcan" "$console" | head -n 80 || true
  done
  step_done "plain tests (budget, alloc, VM)"

  echo "== ThreadSanitizer: the tests that start threads"
  # The capture thread of lrnav run (firmware/threaded_camera), the simulated Pioneer's server
  # thread (pty/TCP tests, lrnav base, lrnav run end to end) and the run harness.
  cmake --preset tsan >/dev/null
  cmake --build --preset tsan --target lrnav lrnav_run_tests lrnav_run_parts_tests lrnav_p3at_tests lrnav_cmd_base_tests
  step_done "tsan build (thread tests)"
  log=build/tsan/ctest.log
  export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1"
  ctest --preset tsan -R '^(Run\.|RunSetup\.|ReplayCamera\.|ThreadedCamera\.|RunRecorder\.|Links/|Tcp/|CmdBase)' \
    >"$log" 2>&1 || { grep -aE "WARNING: ThreadSanitizer|SUMMARY|Failed|\*\*\*" "$log" | head -n 60; failed+=("tsan"); }
  grep -E "tests passed|tests failed out of" "$log" | tail -n 1
  unset TSAN_OPTIONS
  step_done "tsan tests"

  echo "== host suite: AddressSanitizer + UndefinedBehaviorSanitizer"
  cmake --preset asan >/dev/null
  cmake --build --preset asan
  step_done "asan+ubsan build (everything)"
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  log=build/asan/ctest.log
  set +e
  ctest --preset asan -E "$plain" 2>&1 | tee "$log"
  status=${PIPESTATUS[0]}
  set -e
  step_done "asan+ubsan suite"

else
  echo "== host build and tests (plain RelWithDebInfo: the whole suite)"
  cmake --preset default >/dev/null
  cmake --build --preset default
  step_done "host build"
  log=build/default/ctest.log
  set +e
  ctest --preset default 2>&1 | tee "$log"
  status=${PIPESTATUS[0]}
  set -e
  step_done "host suite"
  # What the VM tests saw (formats captured from vivid, recovery after the module was
  # removed, CAN traffic): ctest keeps passing tests' output only in its log files.
  for console in build/default/tests/vm/*/console.log build/default/tests/can/*/console.log; do
    [ -f "$console" ] || continue
    echo "== VM log: $console (checks)"
    grep -aE "CHECK|LRNAV_VM_RESULT|format|recover|candump|vcan" "$console" | head -n 80 || true
  done
fi

echo "== step times"
printf '  %s\n' "${steps[@]}"
printf '  %-34s %4d s\n' "total" $((SECONDS - t_all))
if [ ${#failed[@]} -gt 0 ]; then
  echo "failed steps: ${failed[*]}"
  [ "$status" -ne 0 ] || status=1
fi

echo "== ctest summary (host suite)"
grep -E "tests passed|tests failed out of|Total Test time" "$log" | tail -n 2
exit $status
