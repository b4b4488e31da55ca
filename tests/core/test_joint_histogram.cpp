// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <random>
#include <type_traits>

#include "core/joint_histogram.h"
#include "core/quantise.h"

namespace lrnav {
namespace {

// Marginal and joint n log2 n sums against plain loops over the cells, in the same order
// (so equal to the last bit), for byte and uint16 cells, on joints of up to 255 (resp. 768)
// samples.
template <typename T, int Samples>
void check_sums(uint32_t seed) {
  std::mt19937 rng(seed);
  for (int t = 0; t < 200; ++t) {
    Joint8x8<T> j{};
    // Concentrated (few cells) and spread joints.
    std::uniform_int_distribution<int> cell(0, t % 2 == 0 ? 63 : 9);
    const int n = 1 + t * (Samples - 1) / 199;
    for (int i = 0; i < n; ++i) ++j.c[cell(rng)];
    float rows = 0.0f, cols = 0.0f, s[4] = {0, 0, 0, 0};
    for (int d = 0; d < 8; ++d) {
      uint32_t r = 0, c = 0;
      for (int w = 0; w < 8; ++w) {
        r += j.c[8 * d + w];
        c += j.c[8 * w + d];
      }
      rows += kNLog2N[r];
      cols += kNLog2N[c];
    }
    for (int i = 0; i < 64; ++i) s[i % 4] += kNLog2N[j.c[i]];
    EXPECT_EQ(joint_rows_nlog2n(j), rows) << t;
    EXPECT_EQ(joint_cols_nlog2n(j), cols) << t;
    EXPECT_EQ(joint_sum_nlog2n(j), (s[0] + s[1]) + (s[2] + s[3])) << t;
  }
}

TEST(JointHistogram, SumsEqualPlainLoopsForByteAndWordCells) {
  check_sums<uint8_t, 255>(3);
  check_sums<uint16_t, 768>(4);
}

TEST(JointHistogram, ByteSumOfAWord) {
  EXPECT_EQ(byte_sum(0), 0u);
  EXPECT_EQ(byte_sum(0x0102030405060708ull), 36u);
  EXPECT_EQ(byte_sum(0xff00000000000000ull), 255u);
  EXPECT_EQ(byte_sum(0x1f1f1f1f1f1f1f1full), 248u);  // the largest all-equal word below 256
}

TEST(JointHistogram, CountTypeFollowsTheSampleCount) {
  static_assert(std::is_same_v<joint_count_t<96>, uint8_t>);
  static_assert(std::is_same_v<joint_count_t<255>, uint8_t>);
  static_assert(std::is_same_v<joint_count_t<256>, uint16_t>);
  SUCCEED();
}

TEST(QuantiseMi, EqualsQuantiseFrameAndZeroPadding) {
  std::mt19937 rng(12);
  Frame<32, 24> f;
  for (auto& p : f.px) p = static_cast<uint8_t>(rng() % 200 + 20);
  const FrameStats st = frame_stats(f);
  QuantisedFrame<32, 24> qf;
  for (auto& b : qf.q) b = 0xAA;
  quantise_mi(f, st, qf);
  const Quantiser<kMiBins> q(st);
  for (int i = 0; i < 32 * 24; ++i) ASSERT_EQ(qf.q[static_cast<size_t>(i)], q(f.px[static_cast<size_t>(i)])) << i;
  for (int i = 32 * 24; i < static_cast<int>(qf.q.size()); ++i) ASSERT_EQ(qf.q[static_cast<size_t>(i)], 0) << i;
}

}  // namespace
}  // namespace lrnav
