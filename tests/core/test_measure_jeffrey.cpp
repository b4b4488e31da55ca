// SPDX-License-Identifier: MIT
// Jeffrey divergence (eq. 4.2) against a double-precision reference; symmetry, zero for
// equal frames, growth with change; invalid on frames without information.
#include <gtest/gtest.h>

#include <cmath>

#include "core/measure_jeffrey.h"
#include "tests/core/distance_test_frames.h"

namespace lrnav {
namespace {

template <int W, int H>
double reference_jeffrey(const Frame<W, H>& a, const Frame<W, H>& b) {
  constexpr int kB = kFrameBins;
  double ca[kB] = {}, cb[kB] = {};
  for (uint8_t v : a.px) ca[v * kB / 256] += 1;
  for (uint8_t v : b.px) cb[v * kB / 256] += 1;
  const double n = W * H + kB;  // one pseudo-count per bin
  double j = 0;
  for (int v = 0; v < kB; ++v) {
    const double p = (ca[v] + 1) / n, q = (cb[v] + 1) / n;
    j += p * std::log2(p / q) + q * std::log2(q / p);
  }
  return j;
}

TEST(MeasureJeffrey, MatchesDoubleReferenceOnRandomFrames) {
  for (uint32_t seed = 1; seed <= 30; ++seed) {
    auto a = testing::random_frame<32, 24>(seed);
    auto b = testing::random_frame<32, 24>(seed + 77);
    // Skew b so that the histograms differ a lot as well as a little.
    for (auto& p : b.px) p = static_cast<uint8_t>(p * (seed % 4 + 1) / 4);
    const DistanceMeasure m = measure_jeffrey(a, b);
    ASSERT_TRUE(m.valid);
    const double ref = reference_jeffrey(a, b);
    EXPECT_NEAR(m.value, ref, 1e-4 * ref + 1e-6) << seed;
  }
}

TEST(MeasureJeffrey, MatchesReferenceAtEverySize) {
  const auto a64 = testing::random_frame<64, 48>(3), b64 = testing::zoomed_pattern<64, 48>(1.0);
  EXPECT_NEAR(measure_jeffrey(a64, b64).value, reference_jeffrey(a64, b64), 1e-4);
  const auto a16 = testing::random_frame<16, 12>(3), b16 = testing::zoomed_pattern<16, 12>(1.0);
  EXPECT_NEAR(measure_jeffrey(a16, b16).value, reference_jeffrey(a16, b16), 1e-4);
  const auto a8 = testing::random_frame<8, 6>(3), b8 = testing::zoomed_pattern<8, 6>(1.0);
  EXPECT_NEAR(measure_jeffrey(a8, b8).value, reference_jeffrey(a8, b8), 1e-4);
}

TEST(MeasureJeffrey, ZeroForEqualFramesSymmetricAndGrowing) {
  const auto a = testing::zoomed_pattern<32, 24>(1.0);
  const auto b = testing::zoomed_pattern<32, 24>(1.05);
  const auto c = testing::zoomed_pattern<32, 24>(1.3);
  EXPECT_EQ(measure_jeffrey(a, a).value, 0.0f);
  EXPECT_TRUE(measure_jeffrey(a, a).valid);
  EXPECT_FLOAT_EQ(measure_jeffrey(a, b).value, measure_jeffrey(b, a).value);
  EXPECT_GT(measure_jeffrey(a, b).value, 0.0f);
  EXPECT_GT(measure_jeffrey(a, c).value, measure_jeffrey(a, b).value);
}

TEST(MeasureJeffrey, InvalidOnFramesWithoutInformation) {
  const auto tex = testing::zoomed_pattern<32, 24>(1.0);
  const auto black = testing::uniform_frame<32, 24>(0);
  const auto white = testing::uniform_frame<32, 24>(255);
  const auto grey = testing::noisy_uniform<32, 24>(128, 2.5, 1);
  EXPECT_FALSE(measure_jeffrey(black, black).valid);
  EXPECT_FALSE(measure_jeffrey(white, white).valid);
  EXPECT_FALSE(measure_jeffrey(grey, grey).valid);
  EXPECT_FALSE(measure_jeffrey(tex, black).valid);
  EXPECT_FALSE(measure_jeffrey(white, tex).valid);
}

TEST(MeasureJeffrey, HistogramsOfDifferentTotalsAreRejected) {
  FrameHistogram p, q;
  p.add(10);
  q.add(10);
  q.add(200);
  EXPECT_FALSE(jeffrey_divergence(p, q).valid);
  EXPECT_FALSE(jeffrey_divergence(FrameHistogram{}, FrameHistogram{}).valid);
}

}  // namespace
}  // namespace lrnav
