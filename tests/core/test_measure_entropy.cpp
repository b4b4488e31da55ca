// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/measure_entropy.h"
#include "heading_test_frames.h"

namespace lrnav {
namespace {

// Double-precision reference: quantise as the measure does, count, -sum p log2 p.
template <int W, int H>
std::array<double, W> reference_profile(const Frame<W, H>& f, int& n) {
  const FrameStats st = frame_stats(f);
  const Quantiser<kEntropyBins> q(st);
  constexpr int w = entropy_slice_width(W);
  n = W - w + 1;
  std::array<double, W> out{};
  for (int s = 0; s < n; ++s) {
    std::array<double, kEntropyBins> c{};
    for (int y = 0; y < H; ++y)
      for (int x = s; x < s + w; ++x) c[q(f.at(x, y))] += 1;
    const double N = w * H;
    double h = 0;
    for (double v : c)
      if (v > 0) h -= v / N * std::log2(v / N);
    out[s] = h;
  }
  return out;
}

template <int W, int H>
void check_random() {
  std::mt19937 rng(1234 + W);
  for (int t = 0; t < 30; ++t) {
    const Frame<W, H> f = test::random_frame<W, H>(rng, 0, 40 + 7 * t);
    std::array<float, W> prof{};
    const int n = entropy_profile<W, H>(f, frame_stats(f), prof);
    int rn = 0;
    const auto ref = reference_profile<W, H>(f, rn);
    ASSERT_EQ(n, rn);
    for (int s = 0; s < n; ++s) ASSERT_NEAR(prof[s], ref[s], 2e-4) << "W=" << W << " slice " << s;
  }
}

TEST(MeasureEntropy, ProfileMatchesDoubleReferenceOnRandomFrames) {
  check_random<64, 48>();
  check_random<32, 24>();
  check_random<16, 12>();
  check_random<8, 6>();
}

TEST(MeasureEntropy, PeaksOnTheTexturedSlice) {
  // Flat grey frame with a 4-column band of varied grey levels centred on column 20.5.
  std::mt19937 rng(7);
  Frame32 f = test::uniform_frame<32, 24>(100);
  for (int y = 0; y < 24; ++y)
    for (int x = 19; x <= 22; ++x) f.at(x, y) = static_cast<uint8_t>(rng() % 256);
  const ColumnEstimate e = measure_entropy(f, frame_stats(f));
  ASSERT_TRUE(e.valid);
  EXPECT_NEAR(e.col, 20.5f, 0.6f);
  EXPECT_GT(e.confidence, 0.5f);
}

TEST(MeasureEntropy, SubPixelIsInsideTheFrameAndInvalidOnBlankFrames) {
  for (int v : {0, 128, 255}) {
    const Frame32 f = test::uniform_frame<32, 24>(static_cast<uint8_t>(v));
    EXPECT_FALSE(measure_entropy(f, frame_stats(f)).valid) << int(v);
  }
  // Noise of 10 grey levels only: below the informative range.
  std::mt19937 rng(3);
  const Frame32 n = test::random_frame<32, 24>(rng, 120, 130);
  EXPECT_FALSE(measure_entropy(n, frame_stats(n)).valid);
  for (int t = 0; t < 50; ++t) {
    const Frame32 f = test::random_frame<32, 24>(rng);
    const ColumnEstimate e = measure_entropy(f, frame_stats(f));
    if (!e.valid) continue;
    EXPECT_TRUE(std::isfinite(e.col));
    EXPECT_GE(e.col, -0.5f);
    EXPECT_LE(e.col, 31.5f);
  }
}

TEST(MeasureEntropy, ColumnsAreInThirtyTwoPixelCoordinates) {
  // The same scene at 64x48 and 32x24 gives the same column.
  std::mt19937 rng(11);
  Frame<64, 48> big = test::uniform_frame<64, 48>(90);
  for (int y = 0; y < 48; ++y)
    for (int x = 40; x < 48; ++x) big.at(x, y) = static_cast<uint8_t>(rng() % 256);
  const ColumnEstimate e = measure_entropy(big, frame_stats(big));
  ASSERT_TRUE(e.valid);
  // Band 40..47 at 64 px = columns 19.75..23.25 at 32 px, centre 21.5 - 0.25 = 21.25.
  EXPECT_NEAR(e.col, 21.25f, 0.6f);
}

}  // namespace
}  // namespace lrnav
