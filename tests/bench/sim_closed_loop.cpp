// SPDX-License-Identifier: MIT
// One simulated minute of `lrnav sim`: the controller with the production perception in
// closed loop with the simulated camera and base (issue #4 target: 30 simulated minutes in
// under 60 s of wall time, i.e. one simulated minute in under 2 s).
#include <benchmark/benchmark.h>

#include <chrono>
#include <memory>

#include "firmware/sim_session.h"

namespace {

class HostClock final : public lrnav::hal::Clock {
 public:
  int64_t now_us() const override {
    return std::chrono::duration_cast<std::chrono::microseconds>(
               std::chrono::steady_clock::now().time_since_epoch()).count();
  }
  void sleep_until_us(int64_t) override {}
};

void BM_SimClosedLoopMinute(benchmark::State& state) {
  HostClock host;
  lrnav::hal::NullLog log;
  for (auto _ : state) {
    state.PauseTiming();
    std::unique_ptr<lrnav::fw::PerceptionStage> perception;
    if (!lrnav::fw::make_core_perception(perception).ok()) {
      state.SkipWithError("no production perception in this build");
      return;
    }
    auto session = std::make_unique<lrnav::fw::SimSession>(lrnav::sim::default_world(),
                                                           lrnav::fw::SimSessionOptions{}, host, log);
    if (!session->start(std::move(perception)).ok()) {
      state.SkipWithError("controller did not start");
      return;
    }
    state.ResumeTiming();
    while (session->sim_seconds() < 60.0) session->step();
    benchmark::DoNotOptimize(session->summary().distance_m);
    state.PauseTiming();
    session.reset();
    state.ResumeTiming();
  }
  state.counters["sim_min_per_cpu_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimClosedLoopMinute)->Unit(benchmark::kMillisecond);

}  // namespace
