// SPDX-License-Identifier: MIT
// Simulator cost: rendering one 32x24 frame (issue #4 target: at least 5000 frames/s on one
// core, i.e. at most 200 us per frame), and one control tick of the simulated base.
#include <benchmark/benchmark.h>

#include <cmath>

#include "drivers/sim/render.h"
#include "drivers/sim/sim_base.h"
#include "drivers/sim/score.h"

namespace {

using lrnav::sim::WallMap;

// A walk along the built-in world's spine and cross corridor, turning as it goes, so the
// benchmark sees near walls, far ends, junctions and lights.
void BM_SimRender32x24(benchmark::State& state) {
  const lrnav::sim::World world = lrnav::sim::default_world();
  WallMap map;
  map.build(world.corridors);
  lrnav::sim::Renderer r;
  lrnav::sim::RenderOptions opt;
  opt.column_samples = static_cast<int>(state.range(0));
  r.init(world, map, lrnav::sim::CameraModel{}, opt);
  lrnav::NavFrame f;
  int i = 0;
  for (auto _ : state) {
    const double z = 0.5 + 0.01 * (i % 2800);
    const double yaw = 30.0 * std::sin(0.01 * i);
    r.render(0.2, z, yaw, f);
    benchmark::DoNotOptimize(f.px.data());
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimRender32x24)->Arg(1)->Arg(4)->Arg(8);

// One 33 ms control tick of the base (integration steps and collision checks) plus scoring.
void BM_SimBaseTick(benchmark::State& state) {
  const lrnav::sim::World world = lrnav::sim::default_world();
  WallMap map;
  map.build(world.corridors);
  lrnav::sim::SimBase base(map, world.start);
  lrnav::sim::Scorer score;
  score.init(map);
  (void)base.open();
  (void)base.enable_motors(true);
  int64_t t = 0;
  int i = 0;
  for (auto _ : state) {
    (void)base.command_velocity(0.4f, (i / 60) % 2 ? 0.3f : -0.3f);
    t += 33333;
    (void)base.update(t);
    score.observe(base.footprint());
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SimBaseTick);

}  // namespace
