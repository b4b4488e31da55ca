// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/measure_entropy.h"
#include "core/phase_slice_sum.h"
#include "heading_test_frames.h"

namespace lrnav {
namespace {

// The slice sum of phi = atan(gx / gy) in double, from the Sobel gradients of the frame.
template <int W, int H>
double reference_ap(const Frame<W, H>& f, int s) {
  constexpr int w = entropy_slice_width(W);
  double ap = 0.0;
  for (int x = s; x < s + w; ++x) {
    if (x < 1 || x > W - 2) continue;
    for (int y = 1; y < H - 1; ++y) {
      auto p = [&](int dx, int dy) { return static_cast<double>(f.at(x + dx, y + dy)); };
      const double gx = p(1, -1) + 2 * p(1, 0) + p(1, 1) - p(-1, -1) - 2 * p(-1, 0) - p(-1, 1);
      const double gy = p(-1, 1) + 2 * p(0, 1) + p(1, 1) - p(-1, -1) - 2 * p(0, -1) - p(1, -1);
      if (gx == 0.0) continue;
      ap += gy == 0.0 ? M_PI / 2 : std::atan(gx / gy);
    }
  }
  return ap;
}

TEST(PhaseSliceSum, ProfileMatchesDoubleReferenceOnRandomFrames) {
  std::mt19937 rng(7);
  for (int t = 0; t < 10; ++t) {
    const Frame32 f = test::random_frame<32, 24>(rng, 0, 80 + 10 * t);
    std::array<float, 32> ap{};
    const int n = phase_slice_profile<32, 24>(f, ap);
    ASSERT_EQ(n, 32 - entropy_slice_width(32) + 1);
    for (int s = 0; s < n; ++s) EXPECT_NEAR(ap[static_cast<size_t>(s)], (reference_ap<32, 24>(f, s)), 3e-3) << s;
  }
}

TEST(PhaseSliceSum, MirrorSymmetricFrameHasItsColumnOnTheAxis) {
  std::mt19937 rng(11);
  for (double a : {9.5, 13.5, 15.5, 18.5, 22.5}) {
    const Frame32 f = test::mirrored_frame(rng, a);
    std::array<float, 32> ap{};
    (void)phase_slice_profile<32, 24>(f, ap);
    const int s = static_cast<int>(a - 1.5);  // the slice s .. s + 3 centred on a
    EXPECT_NEAR(ap[static_cast<size_t>(s)], 0.0f, 1e-3f) << a;
    const ColumnEstimate e = measure_phase_slice_sum(f, frame_stats(f));
    ASSERT_TRUE(e.valid) << a;
    EXPECT_NEAR(e.col, a, 0.5) << a;
  }
}

TEST(PhaseSliceSum, InvalidOnBlankFrames) {
  Frame32 f{};
  f.px.fill(128);
  EXPECT_FALSE(measure_phase_slice_sum(f, frame_stats(f)).valid);
  f.px.fill(0);
  EXPECT_FALSE(measure_phase_slice_sum(f, frame_stats(f)).valid);
}

}  // namespace
}  // namespace lrnav
