// SPDX-License-Identifier: MIT
// The protective layer's per-tick cost (issue #10): the vision obstacle cue on one 32x24
// frame (camera task) and SafetyLayer::filter() with a full sonar ring in a corridor
// (watchdog task). docs/safety.md records the figures.
#include <benchmark/benchmark.h>

#include <cmath>

#include "core/obstacle_cue.h"
#include "core/safety_layer.h"
#include "tests/bench/bench_frames.h"

namespace lrnav {
namespace {

void BM_ObstacleCue32(benchmark::State& state) {
  const Frame32 f = bench::frame32(7);
  ObstacleCue<32, 24> cue;
  cue.init(ObstacleCueConfig{});
  cue.update(f, FloorTeacher::self);
  for (auto _ : state) {
    benchmark::DoNotOptimize(cue.update(f, FloorTeacher::self));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ObstacleCue32);

// A Pioneer ring in a 2 m corridor: side transducers see the walls, the front ones nothing.
SafetyInput corridor_ring(int64_t t) {
  static constexpr float kRing[16][3] = {
      {0.147f, 0.136f, 90},    {0.193f, 0.119f, 50},    {0.227f, 0.079f, 30},    {0.245f, 0.027f, 10},
      {0.245f, -0.027f, -10},  {0.227f, -0.079f, -30},  {0.193f, -0.119f, -50},  {0.147f, -0.136f, -90},
      {-0.144f, -0.136f, -90}, {-0.189f, -0.119f, -130}, {-0.223f, -0.079f, -150}, {-0.241f, -0.027f, -170},
      {-0.241f, 0.027f, 170},  {-0.223f, 0.079f, 150},  {-0.189f, 0.119f, 130},  {-0.144f, 0.136f, 90}};
  SafetyInput in;
  in.t_us = t;
  in.v_mps = 0.4f;
  in.w_radps = 0.1f;
  in.n_sonars = 16;
  for (int i = 0; i < 16; ++i) {
    const float h = kRing[i][2] * 0.0174533f;
    const float s = std::fabs(std::sin(h));
    const float r = s > 0.2f ? (1.0f - std::fabs(kRing[i][1])) / s : 5.0f;
    in.sonar[i] = {kRing[i][0], kRing[i][1], kRing[i][2], std::min(r, 5.0f), t, r < 5.0f};
  }
  in.vision_valid = true;
  in.vision_free_m = 3.0f;
  return in;
}

void BM_SafetyFilterCorridor(benchmark::State& state) {
  SafetyLayer layer;
  layer.init(SafetyConfig{});
  int64_t t = 1000000;
  for (auto _ : state) {
    t += 33333;
    benchmark::DoNotOptimize(layer.filter(corridor_ring(t)));
  }
}
BENCHMARK(BM_SafetyFilterCorridor);

}  // namespace
}  // namespace lrnav
