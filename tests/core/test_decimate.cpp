// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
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

TEST(Decimate, AreaWeighsPartlyCoveredPixelsForANonIntegerFactor) {
  // 160x120 -> 64x48 is a factor of 2.5. Reference: the source doubled in both directions
  // (320x240) averaged over whole 5x5 blocks gives the exact area-weighted mean, rounded half up.
  std::vector<uint8_t> src(160 * 120);
  uint32_t seed = 12345;
  for (uint8_t& v : src) {
    seed = seed * 1664525u + 1013904223u;
    v = static_cast<uint8_t>(seed >> 24);
  }
  Frame<64, 48> f;
  ASSERT_TRUE(decimate(GreyView{src.data(), 160, 120, 160, 1}, DecimateMode::area_exact, f).ok());
  int mismatches = 0;
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) {
      int sum = 0;
      for (int v = 5 * y; v < 5 * y + 5; ++v)
        for (int u = 5 * x; u < 5 * x + 5; ++u) sum += src[static_cast<size_t>((v / 2) * 160 + u / 2)];
      mismatches += f.at(x, y) != (sum + 12) / 25 ? 1 : 0;
    }
  EXPECT_EQ(mismatches, 0);
  // Plain area keeps its whole-pixel footprints: columns 0-1 (2 pixels) for output column 0.
  Frame<64, 48> whole;
  ASSERT_TRUE(decimate(GreyView{src.data(), 160, 120, 160, 1}, DecimateMode::area, whole).ok());
  const int s0 = src[0] + src[1] + src[160] + src[161];
  EXPECT_EQ(whole.at(0, 0), (s0 + 2) / 4);
  std::fill(src.begin(), src.end(), uint8_t{77});
  ASSERT_TRUE(decimate(GreyView{src.data(), 160, 120, 160, 1}, DecimateMode::area_exact, f).ok());
  for (uint8_t v : f.px) EXPECT_EQ(v, 77);
}

TEST(Decimate, IntegerFactorsKeepWholePixelFootprints) {
  // 160 -> 8 (factor 20): each output pixel is the plain mean of its 20x20 block.
  std::vector<uint8_t> src(160 * 120);
  for (int y = 0; y < 120; ++y)
    for (int x = 0; x < 160; ++x) src[static_cast<size_t>(y * 160 + x)] = static_cast<uint8_t>(x);
  Frame<8, 6> f, g;
  ASSERT_TRUE(decimate(GreyView{src.data(), 160, 120, 160, 1}, DecimateMode::area, f).ok());
  for (int x = 0; x < 8; ++x) EXPECT_EQ(f.at(x, 3), 20 * x + 10) << x;  // mean 20x + 9.5, rounded up
  ASSERT_TRUE(decimate(GreyView{src.data(), 160, 120, 160, 1}, DecimateMode::area_exact, g).ok());
  EXPECT_EQ(f.px, g.px);
}

// The straightforward area mean: every footprint summed pixel by pixel, rounded half up.
template <int W, int H>
Frame<W, H> reference_area(const GreyView& src) {
  Frame<W, H> out;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const int x0 = x * src.width / W, x1 = (x + 1) * src.width / W;
      const int y0 = y * src.height / H, y1 = (y + 1) * src.height / H;
      uint32_t sum = 0;
      for (int sy = y0; sy < y1; ++sy)
        for (int sx = x0; sx < x1; ++sx) sum += src.at(sx, sy);
      const uint32_t n = static_cast<uint32_t>((x1 - x0) * (y1 - y0));
      out.at(x, y) = static_cast<uint8_t>((sum + n / 2) / n);
    }
  return out;
}

// Every path of the area mode (whole footprints of 2, 4, 5 and 10 columns in registers, the
// general column-sum loop, a pixel step of 2, padded strides) gives the reference's bytes, on
// random sources and on saturated ones (the largest sums).
template <int W, int H>
void check_area_against_reference(std::mt19937& rng, int sw, int sh, int pad, int step) {
  for (int fill : {-1, 255, 0}) {
    const int stride = sw * step + pad;
    std::vector<uint8_t> src(static_cast<size_t>(stride * sh));
    for (auto& b : src) b = static_cast<uint8_t>(fill < 0 ? rng() & 0xff : static_cast<unsigned>(fill));
    const GreyView v{src.data(), sw, sh, stride, step};
    Frame<W, H> f;
    ASSERT_TRUE(decimate(v, DecimateMode::area, f).ok());
    EXPECT_EQ(f.px, (reference_area<W, H>(v).px)) << sw << "x" << sh << " -> " << W << "x" << H << " step " << step;
    if (sw % W == 0 && sh % H == 0) {
      Frame<W, H> g;
      ASSERT_TRUE(decimate(v, DecimateMode::area_exact, g).ok());
      EXPECT_EQ(g.px, f.px) << sw << "x" << sh;
    }
  }
}

TEST(Decimate, AreaEqualsTheFootprintByFootprintMeanOnEveryPath) {
  std::mt19937 rng(17);
  check_area_against_reference<32, 24>(rng, 160, 120, 0, 1);   // 5 x 5 (the render set)
  check_area_against_reference<32, 24>(rng, 160, 120, 7, 1);   // padded rows
  check_area_against_reference<32, 24>(rng, 160, 120, 0, 2);   // YUYV luma: general loop
  check_area_against_reference<32, 24>(rng, 64, 48, 3, 1);     // 2 x 2
  check_area_against_reference<32, 24>(rng, 128, 96, 0, 1);    // 4 x 4
  check_area_against_reference<32, 24>(rng, 320, 240, 0, 1);   // 10 x 10
  check_area_against_reference<32, 24>(rng, 160, 24 * 16, 0, 1);  // 5 x 16: 80 pixels
  check_area_against_reference<32, 24>(rng, 96, 72, 0, 1);     // 3 x 3: general loop
  check_area_against_reference<32, 24>(rng, 100, 75, 5, 1);    // uneven footprints
  check_area_against_reference<16, 12>(rng, 160, 120, 0, 1);   // 10 x 10
  check_area_against_reference<8, 6>(rng, 160, 120, 0, 1);     // 20 x 20: general loop
  check_area_against_reference<64, 48>(rng, 320, 240, 0, 1);   // 5 x 5 at 64 x 48
}

TEST(Decimate, RejectsTooSmallOrInvalidSource) {
  std::vector<uint8_t> src(16 * 12);
  Frame32 f;
  EXPECT_EQ(decimate(GreyView{src.data(), 16, 12, 16, 1}, DecimateMode::pick, f).code, Errc::invalid_argument);
  EXPECT_EQ(decimate(GreyView{nullptr, 64, 48, 64, 1}, DecimateMode::pick, f).code, Errc::invalid_argument);
}

}  // namespace
}  // namespace lrnav
