// SPDX-License-Identifier: MIT
// The per-frame path (decimate -> gate -> eight measures -> filter, through
// Perception<32,24>::process, and each of its stages) allocates nothing after warm-up:
// global operator new is counted, malloc/calloc/realloc are counted through link-time
// wrappers, and Eigen heap allocations abort (EIGEN_RUNTIME_NO_MALLOC with
// set_is_malloc_allowed(false); see CMakeLists.txt).
#include <Eigen/Core>
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <new>
#include <string>
#include <vector>

#include "core/calibration.h"
#include "core/decimate.h"
#include "core/end_wall_ttc.h"
#include "core/frame_entropy.h"
#include "core/gate.h"
#include "core/kalman_filter.h"
#include "core/measure_entropy_diff.h"
#include "core/measure_jeffrey.h"
#include "core/measure_ttc.h"
#include "core/perception.h"

#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "this test needs EIGEN_RUNTIME_NO_MALLOC (see tests/noheap/CMakeLists.txt)"
#endif

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_news{0};
std::atomic<long> g_mallocs{0};
}  // namespace

extern "C" {
void* __real_malloc(size_t n);
void* __real_calloc(size_t n, size_t size);
void* __real_realloc(void* p, size_t n);
void* __wrap_malloc(size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __real_malloc(n);
}
void* __wrap_calloc(size_t n, size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __real_calloc(n, size);
}
void* __wrap_realloc(void* p, size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __real_realloc(p, n);
}
}

namespace {
void* counted_new(size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_news.fetch_add(1, std::memory_order_relaxed);
  void* p = __real_malloc(n == 0 ? 1 : n);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* counted_new_aligned(size_t n, std::align_val_t a) {
  if (g_counting.load(std::memory_order_relaxed)) g_news.fetch_add(1, std::memory_order_relaxed);
  void* p = std::aligned_alloc(static_cast<size_t>(a), ((n + static_cast<size_t>(a) - 1) / static_cast<size_t>(a)) *
                                                           static_cast<size_t>(a));
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
}  // namespace

void* operator new(size_t n) { return counted_new(n); }
void* operator new[](size_t n) { return counted_new(n); }
void* operator new(size_t n, const std::nothrow_t&) noexcept { return __real_malloc(n == 0 ? 1 : n); }
void* operator new[](size_t n, const std::nothrow_t&) noexcept { return __real_malloc(n == 0 ? 1 : n); }
void* operator new(size_t n, std::align_val_t a) { return counted_new_aligned(n, a); }
void* operator new[](size_t n, std::align_val_t a) { return counted_new_aligned(n, a); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, size_t) noexcept { std::free(p); }
void operator delete[](void* p, size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, size_t, std::align_val_t) noexcept { std::free(p); }

namespace lrnav {
namespace {

// Counts allocations between construction and counts(); Eigen's heap is forbidden meanwhile.
class HeapWatch {
 public:
  HeapWatch() {
    g_news = 0;
    g_mallocs = 0;
    Eigen::internal::set_is_malloc_allowed(false);
    g_counting = true;
  }
  ~HeapWatch() { stop(); }
  void stop() {
    g_counting = false;
    Eigen::internal::set_is_malloc_allowed(true);
  }
  long news() const { return g_news.load(); }
  long mallocs() const { return g_mallocs.load(); }
};

struct Source {
  static constexpr int kW = 160, kH = 120;
  std::vector<uint8_t> px = std::vector<uint8_t>(kW * kH);
  GreyView view() const { return GreyView{px.data(), kW, kH, kW, 1}; }
};

// Frames of a drive from the shared set when present, else a synthetic approach.
std::vector<Source> load_drive(int first, int n) {
  std::vector<Source> out(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) {
    char name[96];
    std::snprintf(name, sizeof name, "/datasets/corridor-renders/drive_00c/frame_%04d.pgm", first + k);
    std::ifstream f(std::string(LRNAV_SHARED_DIR) + name, std::ios::binary);
    std::string magic;
    int w = 0, h = 0, maxv = 0;
    Source& s = out[static_cast<size_t>(k)];
    if (f >> magic >> w >> h >> maxv && magic == "P5" && w == Source::kW && h == Source::kH && maxv == 255) {
      f.get();
      f.read(reinterpret_cast<char*>(s.px.data()), static_cast<std::streamsize>(s.px.size()));
      if (f) continue;
    }
    const double scale = 1.0 + 0.02 * k;
    for (int j = 0; j < Source::kH; ++j)
      for (int i = 0; i < Source::kW; ++i) {
        const double u = (i - 79.5) / (5 * scale), v = (j - 59.5) / (5 * scale);
        s.px[static_cast<size_t>(j * Source::kW + i)] =
            static_cast<uint8_t>(std::lround(128 + 60 * std::sin(0.55 * u + 0.9) * std::cos(0.45 * v)));
      }
  }
  return out;
}

TEST(NoHeap, TheWatchCountsWhatItShould) {
  HeapWatch w;
  std::vector<int>* v = new std::vector<int>(100);  // one new for the vector, one for its buffer
  void* (*volatile c_malloc)(size_t) = &std::malloc;  // through a pointer: not elided
  void* m = c_malloc(16);                              // wrapped
  w.stop();
  EXPECT_GE(w.news(), 2);
  EXPECT_GE(w.mallocs(), 1);
  std::free(m);
  delete v;
}

TEST(NoHeapDeathTest, EigenHeapAllocationAborts) {
  EXPECT_DEATH(
      {
        HeapWatch w;
        Eigen::MatrixXf m(8, 8);  // dynamic size: a heap allocation, forbidden
        m.setZero();
        std::printf("%f\n", static_cast<double>(m.sum()));
      },
      "heap allocation is forbidden");
}

TEST(NoHeap, PerceptionProcessAfterWarmUp) {
  const std::vector<Source> src = load_drive(60, 48);
  static Perception<32, 24> per;  // large object: static, as in the firmware
  PerceptionConfig cfg;
  ASSERT_TRUE(per.init(cfg, default_calibration()).ok());
  Frame32 f;
  int64_t t = 0;
  auto run = [&](int from, int to) {
    for (int k = from; k < to; ++k) {
      ASSERT_TRUE(decimate(src[static_cast<size_t>(k)].view(), DecimateMode::area, f).ok());
      const PerceptionOutput& o = per.process(f, t, 0.4f);
      t += 250000;
      ASSERT_TRUE(std::isfinite(o.distance_m));
    }
  };
  run(0, 8);  // warm-up
  HeapWatch w;
  run(8, 48);
  per.reset();  // new corridor: no heap either
  run(0, 8);
  w.stop();
  EXPECT_EQ(w.news(), 0) << "operator new on the per-frame path";
  EXPECT_EQ(w.mallocs(), 0) << "malloc on the per-frame path";
}

TEST(NoHeap, PerceptionWithoutGateAndBadFrames) {
  const std::vector<Source> src = load_drive(100, 12);
  static Perception<32, 24> per;
  PerceptionConfig cfg;
  cfg.gate_enabled = false;
  ASSERT_TRUE(per.init(cfg, default_calibration()).ok());
  Frame32 f;
  Frame32 black;
  black.px.fill(0);
  int64_t t = 0;
  (void)decimate(src[0].view(), DecimateMode::pick, f);
  per.process(f, t, 0.4f);
  HeapWatch w;
  for (int k = 1; k < 12; ++k) {
    t += 250000;
    (void)decimate(src[static_cast<size_t>(k)].view(), DecimateMode::pick, f);
    per.process(k % 4 == 0 ? black : f, t, 0.4f);
  }
  w.stop();
  EXPECT_EQ(w.news(), 0);
  EXPECT_EQ(w.mallocs(), 0);
}

TEST(NoHeap, EachStageOfThePath) {
  const std::vector<Source> src = load_drive(90, 10);
  static EndWallTtc<32, 24> ew;
  Gate gate;
  KalmanParams kp = table_5_1_params();
  kp.huber_k = 2.0f;
  kp.rel_sd[index_of(MeasureId::dist_ttc)] = 0.3f;
  KalmanFilter kf(kp);
  std::array<Frame32, 10> fr{};
  for (size_t k = 0; k < fr.size(); ++k) ASSERT_TRUE(decimate(src[k].view(), DecimateMode::area, fr[k]).ok());
  HeapWatch w;
  Frame32 f;
  for (size_t k = 0; k < fr.size(); ++k) {
    (void)decimate(src[k].view(), DecimateMode::pick, f);
    (void)decimate(src[k].view(), DecimateMode::area, f);
    ew.push(fr[k], static_cast<int64_t>(k) * 250000);
    float h = 0.0f;
    const bool gated = gate.decide(fr[k], &h) == GateDecision::skip;
    Observations z{};
    if (k > 0) {
      const DistanceMeasure tau = measure_ttc(fr[k - 1], fr[k], 0.25f);
      const DistanceMeasure ew_tau = ew.measure(kf.distance_m(), kf.distance_sd_m(), 0.4f, 15.5f, EndWallParams{});
      z[index_of(MeasureId::dist_ttc)] = Observation{ttc_distance_m(ew_tau.valid ? ew_tau : tau, 0.4f).value, 1.0f,
                                                     ew_tau.valid || tau.valid};
      const DistanceMeasure j = measure_jeffrey(fr[k - 1], fr[k]);
      z[index_of(MeasureId::dist_jeffrey)] = Observation{j.value, 1.0f, j.valid};
      const DistanceMeasure e = measure_entropy_diff(fr[k - 1], fr[k]);
      z[index_of(MeasureId::dist_entropy)] = Observation{e.value, 1.0f, e.valid};
    }
    kf.step(0.25f, z, gated);
    kf.observe_speed(0.4f);
    (void)kf.observation_matrix();
  }
  w.stop();
  EXPECT_EQ(w.news(), 0);
  EXPECT_EQ(w.mallocs(), 0);
}

}  // namespace
}  // namespace lrnav
