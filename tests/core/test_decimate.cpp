// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <vector>

#include "core/decimate.h"

namespace lrnav {
namespace {

TEST(Decimate, PickMatchesRenderSetConvention) {
  // 160x120 source whose pixel value encodes its column: output column c samples 5c+2.
  std::vector<uint8_t> src(160 * 120);
  for (int y = 0; y < 120; ++y)
    for (int x = 0; x < 160; ++x) src[y * 160 + x] = static_cast<uint8_t>(x);
  Frame32 f;
  ASSERT_TRUE(decimate(GreyView{src.data(), 160, 120, 160, 1}, DecimateMode::pick, f).ok());
  for (int c = 0; c < 32; ++c) EXPECT_EQ(f.at(c, 10), 5 * c + 2);
}

TEST(Decimate, YuyvLumaThroughPixelStep) {
  // 64x48 YUYV: Y at even bytes, chroma 0xEE at odd ones (must never be sampled).
  std::vector<uint8_t> src(64 * 48 * 2, 0xEE);
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) src[(y * 64 + x) * 2] = static_cast<uint8_t>(x + y);
  Frame32 f;
  ASSERT_TRUE(decimate(GreyView{src.data(), 64, 48, 128, 2}, DecimateMode::pick, f).ok());
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 32; ++x) EXPECT_EQ(f.at(x, y), (2 * x + 1) + (2 * y + 1));
}

TEST(Decimate, AreaAveragesFootprint) {
  std::vector<uint8_t> src(64 * 48);
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) src[y * 64 + x] = static_cast<uint8_t>((x % 2) * 100);
  Frame32 f;
  ASSERT_TRUE(decimate(GreyView{src.data(), 64, 48, 64, 1}, DecimateMode::area, f).ok());
  for (uint8_t v : f.px) EXPECT_EQ(v, 50);
}

TEST(Decimate, RejectsTooSmallOrInvalidSource) {
  std::vector<uint8_t> src(16 * 12);
  Frame32 f;
  EXPECT_EQ(decimate(GreyView{src.data(), 16, 12, 16, 1}, DecimateMode::pick, f).code, Errc::invalid_argument);
  EXPECT_EQ(decimate(GreyView{nullptr, 64, 48, 64, 1}, DecimateMode::pick, f).code, Errc::invalid_argument);
}

}  // namespace
}  // namespace lrnav
