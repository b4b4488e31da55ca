// SPDX-License-Identifier: MIT
// Entropy difference (section 4.3) against a double-precision reference; invalid on frames
// without information.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/frame_entropy.h"
#include "core/measure_entropy_diff.h"
#include "tests/core/distance_test_frames.h"

namespace lrnav {
namespace {

template <int W, int H>
double reference_entropy(const Frame<W, H>& f) {
  constexpr int kB = kFrameBins;
  double c[kB] = {};
  for (uint8_t v : f.px) c[v * kB / 256] += 1;
  double h = 0;
  for (double n : c) {
    if (n > 0) h -= n / (W * H) * std::log2(n / (W * H));
  }
  return h;
}

TEST(FrameEntropy, MatchesDoubleReference) {
  for (uint32_t seed = 1; seed <= 20; ++seed) {
    auto f = testing::random_frame<32, 24>(seed);
    for (auto& p : f.px) p = static_cast<uint8_t>(p / (seed % 5 + 1));
    EXPECT_NEAR(frame_entropy_bits(f), reference_entropy(f), 2e-5) << seed;
  }
  const auto z = testing::zoomed_pattern<64, 48>(1.0);
  EXPECT_NEAR(frame_entropy_bits(z), reference_entropy(z), 2e-5);
}

TEST(MeasureEntropyDiff, MatchesDoubleReference) {
  for (uint32_t seed = 1; seed <= 20; ++seed) {
    const auto a = testing::random_frame<32, 24>(seed);
    auto b = testing::zoomed_pattern<32, 24>(1.0 + 0.01 * seed);
    const DistanceMeasure m = measure_entropy_diff(a, b);
    ASSERT_TRUE(m.valid);
    EXPECT_NEAR(m.value, reference_entropy(a) - reference_entropy(b), 4e-5) << seed;
  }
  const auto a8 = testing::random_frame<8, 6>(5), b8 = testing::zoomed_pattern<8, 6>(1.0);
  EXPECT_NEAR(measure_entropy_diff(a8, b8).value, reference_entropy(a8) - reference_entropy(b8), 4e-5);
}

TEST(MeasureEntropyDiff, SignAndZero) {
  const auto a = testing::zoomed_pattern<32, 24>(1.0);
  EXPECT_EQ(measure_entropy_diff(a, a).value, 0.0f);
  const auto r = testing::random_frame<32, 24>(9);  // ~5 bits, more than the pattern
  EXPECT_LT(measure_entropy_diff(a, r).value, 0.0f);
  EXPECT_GT(measure_entropy_diff(r, a).value, 0.0f);
}

TEST(MeasureEntropyDiff, InvalidOnFramesWithoutInformation) {
  const auto tex = testing::zoomed_pattern<32, 24>(1.0);
  const auto black = testing::uniform_frame<32, 24>(0);
  const auto white = testing::uniform_frame<32, 24>(255);
  const auto grey = testing::noisy_uniform<32, 24>(128, 2.5, 3);
  EXPECT_FALSE(measure_entropy_diff(black, tex).valid);
  EXPECT_FALSE(measure_entropy_diff(tex, white).valid);
  EXPECT_FALSE(measure_entropy_diff(grey, grey).valid);
  EXPECT_FALSE(entropy_difference(std::numeric_limits<float>::quiet_NaN(), 1.0f).valid);
  EXPECT_FALSE(entropy_difference(1.0f, std::numeric_limits<float>::infinity()).valid);
}

}  // namespace
}  // namespace lrnav
