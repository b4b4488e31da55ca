// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "core/measure_symmetry.h"
#include "heading_test_frames.h"

namespace lrnav {
namespace {

template <int W, int H>
double reference_mi(const Frame<W, H>& f, int j) {
  const Quantiser<kSymmetryBins> q(frame_stats(f));
  constexpr int K = symmetry_half_width(W);
  const int l0 = (j % 2 == 0) ? j / 2 - 1 : (j - 1) / 2;
  const int r0 = (j % 2 == 0) ? j / 2 + 1 : (j + 1) / 2;
  if (l0 - (K - 1) < 0 || r0 + (K - 1) >= W) return -1.0;
  std::map<std::pair<int, int>, double> joint;
  std::map<int, double> pl, pr;
  const double N = K * H;
  for (int y = 0; y < H; ++y)
    for (int k = 0; k < K; ++k) {
      const int a = q(f.at(l0 - k, y)), b = q(f.at(r0 + k, y));
      joint[{a, b}] += 1 / N;
      pl[a] += 1 / N;
      pr[b] += 1 / N;
    }
  double mi = 0;
  for (auto& [ab, p] : joint) mi += p * std::log2(p / (pl[ab.first] * pr[ab.second]));
  return mi;
}

template <int W, int H>
void check_random() {
  std::mt19937 rng(99 + W);
  for (int t = 0; t < 20; ++t) {
    Frame<W, H> f = test::random_frame<W, H>(rng, 0, 60 + 9 * t);
    std::array<float, 2 * W> prof{};
    const int n = symmetry_profile<W, H>(f, frame_stats(f), prof);
    ASSERT_EQ(n, 2 * W - 1);
    for (int j = 0; j < n; ++j) {
      const double ref = reference_mi<W, H>(f, j);
      if (ref < 0) { EXPECT_EQ(prof[j], -1.0f); continue; }
      ASSERT_NEAR(prof[j], std::max(ref, 0.0), 2e-4) << "W=" << W << " axis " << j;
    }
  }
}

TEST(MeasureSymmetry, ProfileMatchesDoubleReferenceOnRandomFrames) {
  check_random<64, 48>();
  check_random<32, 24>();
  check_random<16, 12>();
}

TEST(MeasureSymmetry, MirrorSymmetricFrameHasItsColumnOnTheAxis) {
  std::mt19937 rng(5);
  for (double a : {8.0, 12.5, 15.5, 16.0, 19.5, 23.0}) {
    const Frame32 f = test::mirrored_frame(rng, a);
    const ColumnEstimate e = measure_symmetry(f, frame_stats(f));
    ASSERT_TRUE(e.valid) << a;
    EXPECT_NEAR(e.col, a, 0.26) << a;
    EXPECT_GT(e.confidence, 0.3f) << a;
  }
}

TEST(MeasureSymmetry, InvalidOnBlankFramesFiniteOnRandom) {
  for (int v : {0, 77, 255}) {
    const Frame32 f = test::uniform_frame<32, 24>(static_cast<uint8_t>(v));
    EXPECT_FALSE(measure_symmetry(f, frame_stats(f)).valid);
  }
  std::mt19937 rng(8);
  for (int t = 0; t < 30; ++t) {
    const Frame<8, 6> f = test::random_frame<8, 6>(rng);
    const ColumnEstimate e = measure_symmetry(f, frame_stats(f));
    if (e.valid) {
      EXPECT_TRUE(std::isfinite(e.col) && e.col >= -0.5f && e.col <= 31.5f);
    }
  }
}

}  // namespace
}  // namespace lrnav
