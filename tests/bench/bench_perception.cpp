// SPDX-License-Identifier: MIT
// Per-stage benchmarks of the perception path at 32x24 (Table 8.1 of the dissertation):
// decimation, histogram/entropy, gate, the eight measures, the filter, and the whole frame.
#include <benchmark/benchmark.h>

#include "core/calibration.h"
#include "core/decimate.h"
#include "core/end_wall_ttc.h"
#include "core/frame_entropy.h"
#include "core/frame_stats.h"
#include "core/gate.h"
#include "core/kalman_filter.h"
#include "core/measure_entropy.h"
#include "core/measure_entropy_diff.h"
#include "core/measure_jeffrey.h"
#include "core/measure_lights.h"
#include "core/measure_phase.h"
#include "core/phase_slice_sum.h"
#include "core/measure_symmetry.h"
#include "core/measure_ttc.h"
#include "core/measure_vanishing_point.h"
#include "core/perception.h"
#include "tests/bench/bench_frames.h"

namespace lrnav {
namespace {

using bench::frame32;
using bench::source_image;

void BM_DecimatePick160To32(benchmark::State& state) {
  const auto src = source_image(100);
  Frame32 out;
  for (auto _ : state) {
    benchmark::DoNotOptimize(decimate(src.view(), DecimateMode::pick, out));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_DecimatePick160To32);

void BM_DecimateArea160To32(benchmark::State& state) {
  const auto src = source_image(100);
  Frame32 out;
  for (auto _ : state) {
    benchmark::DoNotOptimize(decimate(src.view(), DecimateMode::area, out));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_DecimateArea160To32);

void BM_HistogramEntropy(benchmark::State& state) {
  const Frame32 f = frame32(100);
  for (auto _ : state) {
    benchmark::DoNotOptimize(f);
    benchmark::DoNotOptimize(frame_entropy_bits(f));
  }
}
BENCHMARK(BM_HistogramEntropy);

void BM_FrameStats(benchmark::State& state) {
  const Frame32 f = frame32(100);
  for (auto _ : state) {
    benchmark::DoNotOptimize(f);
    benchmark::DoNotOptimize(frame_stats(f));
  }
}
BENCHMARK(BM_FrameStats);

// What Perception::process does: statistics and histogram in one pass, entropy from it.
void BM_FrameStatsHistogramEntropy(benchmark::State& state) {
  const Frame32 f = frame32(100);
  for (auto _ : state) {
    benchmark::DoNotOptimize(f);
    FrameStats st;
    FrameHistogram h;
    frame_stats_histogram(f, st, h);
    benchmark::DoNotOptimize(st);
    benchmark::DoNotOptimize(entropy_bits(h));
  }
}
BENCHMARK(BM_FrameStatsHistogramEntropy);

void BM_Gate(benchmark::State& state) {
  const Frame32 f = frame32(100);
  Gate g;
  g.decide(f);
  for (auto _ : state) {
    benchmark::DoNotOptimize(f);
    benchmark::DoNotOptimize(g.decide(f));
  }
}
BENCHMARK(BM_Gate);

void BM_MeasureEntropy(benchmark::State& state) {
  const Frame32 f = frame32(100);
  const FrameStats st = frame_stats(f);
  for (auto _ : state) benchmark::DoNotOptimize(measure_entropy(f, st));
}
BENCHMARK(BM_MeasureEntropy);

void BM_MeasureSymmetry(benchmark::State& state) {
  const Frame32 f = frame32(100);
  const FrameStats st = frame_stats(f);
  for (auto _ : state) benchmark::DoNotOptimize(measure_symmetry(f, st));
}
BENCHMARK(BM_MeasureSymmetry);

void BM_MeasurePhase(benchmark::State& state) {
  const Frame32 f = frame32(100);
  const FrameStats st = frame_stats(f);
  for (auto _ : state) benchmark::DoNotOptimize(measure_phase(f, st, 11.5f));
}
BENCHMARK(BM_MeasurePhase);

// Section 3.3 as written (slice sums of the Sobel phase), for the comparison only.
void BM_MeasurePhaseSliceSum(benchmark::State& state) {
  const Frame32 f = frame32(100);
  const FrameStats st = frame_stats(f);
  for (auto _ : state) benchmark::DoNotOptimize(measure_phase_slice_sum(f, st));
}
BENCHMARK(BM_MeasurePhaseSliceSum);

void BM_MeasureVanishingPoint(benchmark::State& state) {
  const Frame32 f = frame32(100);
  const FrameStats st = frame_stats(f);
  for (auto _ : state) benchmark::DoNotOptimize(measure_vanishing_point(f, st, 11.5f));
}
BENCHMARK(BM_MeasureVanishingPoint);

void BM_MeasureLights(benchmark::State& state) {
  const Frame32 f = frame32(100);
  const FrameStats st = frame_stats(f);
  const LightsParams p{};
  for (auto _ : state) benchmark::DoNotOptimize(measure_lights(f, st, p));
}
BENCHMARK(BM_MeasureLights);

void BM_MeasureTtc(benchmark::State& state) {
  const Frame32 a = frame32(99), b = frame32(100);
  TtcParams p;
  p.refine = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(measure_ttc(a, b, 0.25f, p));
}
BENCHMARK(BM_MeasureTtc)->Arg(0)->Arg(1)->Arg(2);

// End-wall TTC at 6 m (window about the vanishing point, baseline from the history) and at
// 2 m (window = most of the frame).
void BM_EndWallTtc(benchmark::State& state) {
  static EndWallTtc<32, 24> ew;
  ew.reset();
  for (int k = 92; k <= 100; ++k) ew.push(frame32(k), (k - 92) * 250000);
  const float d = static_cast<float>(state.range(0));
  const EndWallParams p;
  for (auto _ : state) benchmark::DoNotOptimize(ew.measure(d, 0.5f, 0.4f, 15.5f, p));
}
BENCHMARK(BM_EndWallTtc)->Arg(6)->Arg(2);

void BM_MeasureJeffrey(benchmark::State& state) {
  const Frame32 a = frame32(99), b = frame32(100);
  for (auto _ : state) benchmark::DoNotOptimize(measure_jeffrey(a, b));
}
BENCHMARK(BM_MeasureJeffrey);

void BM_MeasureEntropyDiff(benchmark::State& state) {
  const Frame32 a = frame32(99), b = frame32(100);
  for (auto _ : state) benchmark::DoNotOptimize(measure_entropy_diff(a, b));
}
BENCHMARK(BM_MeasureEntropyDiff);

// The two distance measures as the per-frame path computes them: from this frame's histogram
// (made once for the gate) and the previous processed frame's histogram and entropy.
void BM_JeffreyFromHistograms(benchmark::State& state) {
  const FrameHistogram a = frame_histogram(frame32(99)), b = frame_histogram(frame32(100));
  for (auto _ : state) {
    benchmark::DoNotOptimize(a);
    benchmark::DoNotOptimize(jeffrey_divergence(a, b));
  }
}
BENCHMARK(BM_JeffreyFromHistograms);

void BM_EntropyDiffFromHistogram(benchmark::State& state) {
  const float h_prev = frame_entropy_bits(frame32(99));
  const FrameHistogram b = frame_histogram(frame32(100));
  for (auto _ : state) {
    benchmark::DoNotOptimize(b);
    benchmark::DoNotOptimize(entropy_difference(h_prev, entropy_bits(b)));
  }
}
BENCHMARK(BM_EntropyDiffFromHistogram);

void BM_KalmanStep(benchmark::State& state) {
  KalmanFilter kf;
  Observations z{};
  for (size_t i = 0; i < z.size(); ++i) z[i] = Observation{i < 5 ? 1.0f : 14.0f, 1.0f, true};
  for (auto _ : state) {
    benchmark::DoNotOptimize(kf.step(0.25f, z, false));
    if (kf.distance_m() < 2.0f) kf.reset();
  }
}
BENCHMARK(BM_KalmanStep);

void BM_KalmanPredictOnly(benchmark::State& state) {
  KalmanFilter kf;
  for (auto _ : state) {
    kf.predict(0.25f);
    benchmark::DoNotOptimize(kf.state());
    if (kf.distance_m() < 2.0f) kf.reset();
  }
}
BENCHMARK(BM_KalmanPredictOnly);

// The per-frame path after decimation (decimation is benchmarked above, as Table 8.1
// lists downsampling apart): Perception::process with the gate off, i.e. entropy, the eight
// measures (end-wall TTC over the frame history), fusion and filter, on area-decimated
// frames 99 and 100 of drive_00c in turn (about 6 m from the end).
void BM_PipelineFullFrame(benchmark::State& state) {
  static Perception<32, 24> per;
  PerceptionConfig cfg;
  cfg.gate_enabled = false;
  if (!per.init(cfg, default_calibration()).ok()) {
    state.SkipWithError("Perception::init failed");
    return;
  }
  std::array<Frame32, 2> f{};
  (void)decimate(source_image(99).view(), DecimateMode::area, f[0]);
  (void)decimate(source_image(100).view(), DecimateMode::area, f[1]);
  int64_t t = 0;
  size_t k = 0;
  for (auto _ : state) {
    t += 250000;
    benchmark::DoNotOptimize(per.process(f[k++ & 1], t, 0.4f));
  }
}
BENCHMARK(BM_PipelineFullFrame);

// A frame the gate skips: entropy, gate decision, history push, filter prediction and
// speed observation.
void BM_PipelineGatedFrame(benchmark::State& state) {
  static Perception<32, 24> per;
  PerceptionConfig cfg;
  cfg.gate_max_skips = 0;  // the cost of a gated frame: never force processing
  if (!per.init(cfg, default_calibration()).ok()) {
    state.SkipWithError("Perception::init failed");
    return;
  }
  Frame32 f;
  (void)decimate(source_image(100).view(), DecimateMode::area, f);
  int64_t t = 0;
  per.process(f, t, 0.4f);  // first frame: processed, becomes the reference
  for (auto _ : state) {
    t += 250000;
    const PerceptionOutput& o = per.process(f, t, 0.4f);
    if (!o.gated) {
      state.SkipWithError("frame was not gated");
      return;
    }
    benchmark::DoNotOptimize(o);
  }
}
BENCHMARK(BM_PipelineGatedFrame);

}  // namespace
}  // namespace lrnav
