// SPDX-License-Identifier: MIT
// Cost of the junction classifier and its inputs (docs/performance-geometry.md).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/corridor_geometry.h"
#include "core/floor_homography.h"
#include "core/junction_classifier.h"
#include "core/omni_unwrap.h"
#include "core/opening_entropy.h"
#include "core/strip_entropy.h"

namespace {

using namespace lrnav;

std::vector<float> t_curve(int n) {
  std::vector<float> e(static_cast<size_t>(n));
  std::mt19937 rng(5);
  std::normal_distribution<float> nd(0.0f, 0.08f);
  for (int k = 0; k < n; ++k) {
    const float th = 360.0f * static_cast<float>(k) / static_cast<float>(n);
    float v = 3.0f;
    for (float o : {60.0f, 150.0f, 240.0f}) {
      float d = std::fabs(th - o);
      d = d > 180.0f ? 360.0f - d : d;
      v += 1.5f * std::exp(-d * d / 648.0f);
    }
    e[static_cast<size_t>(k)] = v + nd(rng);
  }
  return e;
}

void BM_ClassifyJunction(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  const std::vector<float> e = t_curve(n);
  const JunctionParams p;
  JunctionResult r;
  for (auto _ : st) {
    benchmark::DoNotOptimize(classify_junction(e.data(), n, 360.0f / static_cast<float>(n), p, r));
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_ClassifyJunction)->Arg(120)->Arg(180)->Arg(360)->Arg(1440);

void BM_OpeningEntropy32x24(benchmark::State& st) {
  Frame32 f;
  std::mt19937 rng(1);
  for (uint8_t& v : f.px) v = static_cast<uint8_t>(rng() % 256);
  for (auto _ : st) benchmark::DoNotOptimize(opening_entropy(f));
}
BENCHMARK(BM_OpeningEntropy32x24);

void BM_StripColumnEntropy180x30(benchmark::State& st) {
  std::vector<uint8_t> px(180 * 30);
  std::mt19937 rng(2);
  for (uint8_t& v : px) v = static_cast<uint8_t>(rng() % 256);
  const GreyView v{px.data(), 180, 30, 180, 1};
  std::vector<float> e(180);
  for (auto _ : st) benchmark::DoNotOptimize(strip_column_entropy(v, 7, StripMeasure::gradient, e.data(), 180));
}
BENCHMARK(BM_StripColumnEntropy180x30);

void BM_OmniUnwrap360x60(benchmark::State& st) {
  std::vector<uint8_t> px(480 * 480);
  std::mt19937 rng(3);
  for (uint8_t& v : px) v = static_cast<uint8_t>(rng() % 256);
  const GreyView v{px.data(), 480, 480, 480, 1};
  const OmniMirror m{240.0f, 240.0f, 60.0f, 220.0f, 0.0f, false};
  Frame<360, 60> out;
  const OmniSampling s = st.range(0) ? OmniSampling::bilinear : OmniSampling::nearest;
  for (auto _ : st) {
    benchmark::DoNotOptimize(omni_unwrap(v, m, s, out));
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_OmniUnwrap360x60)->Arg(0)->Arg(1);

}  // namespace

namespace {

// A 32x24 corridor like the unit test's: walls at -1.5 m and +0.5 m, dark baseboard, floor.
lrnav::Frame32 bench_corridor() {
  lrnav::Frame32 f;
  for (int y = 0; y < 24; ++y) {
    for (int x = 0; x < 32; ++x) {
      const float a = static_cast<float>(x) < 15.5f ? -0.3f : 0.9f;
      const float b = 11.5f + a * (static_cast<float>(x) - 15.5f);
      const float yy = static_cast<float>(y);
      f.at(x, y) = static_cast<uint8_t>(yy > b ? 100 + (x * 7 + y * 13) % 9 : (yy > b - 1.0f ? 40 : 150 + (x * 5) % 7));
    }
  }
  return f;
}

void BM_CorridorGeometry32x24(benchmark::State& st) {
  const lrnav::Frame32 f = bench_corridor();
  lrnav::FloorHomography h;
  lrnav::floor_homography_from_camera(0.45f, 0.0f, 56.0f, 32, 24, h);
  lrnav::GeometryColumns c;
  c.lights = lrnav::ColumnEstimate{15.5f, 1.0f, true};
  c.entropy = lrnav::ColumnEstimate{14.0f, 1.0f, true};
  c.symmetry = lrnav::ColumnEstimate{16.5f, 1.0f, true};
  const lrnav::GeometryParams p;
  lrnav::CorridorGeometry g;
  for (auto _ : st) {
    benchmark::DoNotOptimize(lrnav::corridor_geometry(f, c, h, p, g));
    benchmark::DoNotOptimize(g);
  }
}
BENCHMARK(BM_CorridorGeometry32x24);

void BM_FloorHomographyFromPoints(benchmark::State& st) {
  const std::array<lrnav::ImagePoint, 4> img{{{10.2f, 20.1f}, {21.7f, 19.6f}, {22.9f, 16.3f}, {9.4f, 16.8f}}};
  const std::array<lrnav::FloorPoint, 4> flo{{{-0.3f, 1.2f}, {0.3f, 1.2f}, {0.3f, 1.8f}, {-0.3f, 1.8f}}};
  lrnav::FloorHomography h;
  for (auto _ : st) {
    benchmark::DoNotOptimize(lrnav::floor_homography_from_points(img, flo, h));
    benchmark::DoNotOptimize(h);
  }
}
BENCHMARK(BM_FloorHomographyFromPoints);

}  // namespace
