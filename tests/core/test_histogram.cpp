// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/histogram.h"
#include "core/nlog2n.h"

namespace lrnav {
namespace {

TEST(NLog2N, MatchesLibm) {
  for (int n = 1; n <= kNLog2NMax; ++n) {
    const double ref = n * std::log2(static_cast<double>(n));
    ASSERT_NEAR(kNLog2N[n], ref, 1e-6 * ref + 1e-6) << n;
  }
  EXPECT_EQ(kNLog2N[0], 0.0f);
}

TEST(Histogram, EntropyOfUniformAndSingleBin) {
  Histogram<16> h;
  for (int v = 0; v < 256; ++v) h.add(static_cast<uint8_t>(v));
  EXPECT_NEAR(entropy_bits(h), 4.0f, 1e-5f);
  h.clear();
  for (int i = 0; i < 100; ++i) h.add(7);
  EXPECT_EQ(entropy_bits(h), 0.0f);
  h.clear();
  EXPECT_EQ(entropy_bits(h), 0.0f);
}

TEST(Histogram, EntropyMatchesDoubleReferenceOnRandomData) {
  std::mt19937 rng(42);
  for (int trial = 0; trial < 50; ++trial) {
    Histogram<32> h;
    const int n = 1 + static_cast<int>(rng() % 3000);
    for (int i = 0; i < n; ++i) h.add(static_cast<uint8_t>(rng() % (1 + trial * 5)));
    double ref = 0.0;
    for (uint16_t c : h.count) {
      if (c) {
        const double p = static_cast<double>(c) / n;
        ref -= p * std::log2(p);
      }
    }
    ASSERT_NEAR(entropy_bits(h), ref, 1e-4) << trial;
  }
}

}  // namespace
}  // namespace lrnav
