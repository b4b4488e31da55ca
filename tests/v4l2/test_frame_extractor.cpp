// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>
#include <turbojpeg.h>

#include <cstdlib>
#include <vector>

#include "drivers/v4l2/fourcc.h"
#include "drivers/v4l2/frame_extractor.h"
#include "drivers/v4l2/jpeg_scale.h"
#include "tests/v4l2/jpeg_test_data.h"

namespace lrnav::v4l2 {
namespace {

using testing::compress_jpeg;
using testing::make_grey;

// A smooth pattern that survives JPEG: vertical bars of 80 pixels, brighter to the left,
// plus a gentle vertical gradient.
int bars(int x, int y) { return 220 - (x / 80) * 25 - y / 24; }

TEST(JpegScale, SmallestFactorStillAtLeastTheFrame) {
  const ScaleFactor f[] = {{2, 1}, {1, 1}, {3, 4}, {1, 2}, {3, 8}, {1, 4}, {1, 8}};
  Result<ScaleFactor> r = choose_jpeg_scale(f, 7, 640, 480, 32, 24);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->num, 1);
  EXPECT_EQ(r->den, 8);  // 80x60
  r = choose_jpeg_scale(f, 7, 160, 120, 32, 24);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->den, 4);  // 1/8 would be 20x15; 1/4 gives 40x30, 3/8 a larger 60x45
  r = choose_jpeg_scale(f, 7, 256, 192, 32, 24);
  EXPECT_EQ(r->den, 8);  // exactly 32x24
  r = choose_jpeg_scale(f, 7, 32, 24, 32, 24);
  EXPECT_EQ(r->num, 1);
  EXPECT_EQ(r->den, 1);  // never upscaled (2/1 is ignored)
  EXPECT_EQ(choose_jpeg_scale(f, 7, 30, 24, 32, 24).status().code, Errc::invalid_argument);
  EXPECT_EQ(choose_jpeg_scale(f, 0, 640, 480, 32, 24).status().code, Errc::invalid_argument);
}

TEST(JpegScale, TurboJpegFactorsGiveOneEighthFor640x480) {
  int n = 0;
  const tjscalingfactor* tf = tjGetScalingFactors(&n);
  ASSERT_NE(tf, nullptr);
  std::vector<ScaleFactor> f;
  for (int i = 0; i < n; ++i) f.push_back({tf[i].num, tf[i].denom});
  Result<ScaleFactor> r = choose_jpeg_scale(f.data(), n, 640, 480, 32, 24);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(scaled(640, *r), 80);
  EXPECT_EQ(scaled(480, *r), 60);
}

TEST(FrameExtractor, GreyStraightFromTheBufferWithPaddedRows) {
  const int w = 640, h = 480, stride = 672;
  std::vector<uint8_t> buf(static_cast<size_t>(stride) * h, 0xEE);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) buf[static_cast<size_t>(y) * stride + x] = static_cast<uint8_t>((x / 20 + y / 20) & 0xff);
  FrameExtractor fx;
  ASSERT_TRUE(fx.configure(kFourccGrey, w, h, stride, DecimateMode::pick, false).ok());
  NavFrame f;
  ASSERT_TRUE(fx.extract(buf.data(), buf.size(), f).ok());
  // pick samples column (2c+1)*640/64 = 20c+10 and row 20r+10.
  for (int r = 0; r < NavFrame::kHeight; ++r)
    for (int c = 0; c < NavFrame::kWidth; ++c) ASSERT_EQ(f.at(c, r), c + r) << c << "," << r;
  EXPECT_FALSE(fx.full_image().valid());
}

TEST(FrameExtractor, YuyvUsesOnlyTheLumaSamples) {
  const int w = 640, h = 480;
  std::vector<uint8_t> buf(static_cast<size_t>(w) * 2 * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      buf[(static_cast<size_t>(y) * w + x) * 2] = static_cast<uint8_t>(x / 20 * 4 + y / 20);
      buf[(static_cast<size_t>(y) * w + x) * 2 + 1] = 0xEE;  // chroma: must never show up
    }
  FrameExtractor fx;
  ASSERT_TRUE(fx.configure(kFourccYuyv, w, h, 0, DecimateMode::pick, true).ok());
  NavFrame f;
  ASSERT_TRUE(fx.extract(buf.data(), buf.size(), f).ok());
  for (int r = 0; r < NavFrame::kHeight; ++r)
    for (int c = 0; c < NavFrame::kWidth; ++c) ASSERT_EQ(f.at(c, r), c * 4 + r);
  // keep_full: the whole luma plane.
  const GreyView full = fx.full_image();
  ASSERT_TRUE(full.valid());
  EXPECT_EQ(full.width, 640);
  EXPECT_EQ(full.at(639, 479), 31 * 4 + 23);
  // Area mode averages luma only too.
  ASSERT_TRUE(fx.configure(kFourccYuyv, w, h, 0, DecimateMode::area, false).ok());
  ASSERT_TRUE(fx.extract(buf.data(), buf.size(), f).ok());
  EXPECT_EQ(f.at(3, 2), 3 * 4 + 2);
}

TEST(FrameExtractor, ShortUncompressedBufferIsCorrupt) {
  std::vector<uint8_t> buf(640 * 480 - 1);
  FrameExtractor fx;
  ASSERT_TRUE(fx.configure(kFourccGrey, 640, 480, 640, DecimateMode::pick, false).ok());
  NavFrame f;
  EXPECT_EQ(fx.extract(buf.data(), buf.size(), f).code, Errc::corrupt);
}

TEST(FrameExtractor, RejectsBadConfiguration) {
  FrameExtractor fx;
  EXPECT_EQ(fx.configure(fourcc('R', 'G', 'B', '3'), 640, 480, 0, DecimateMode::pick, false).code, Errc::not_supported);
  EXPECT_EQ(fx.configure(kFourccGrey, 16, 12, 0, DecimateMode::pick, false).code, Errc::invalid_argument);
  EXPECT_EQ(fx.configure(kFourccYuyv, 640, 480, 640, DecimateMode::pick, false).code, Errc::invalid_argument);
  NavFrame f;
  uint8_t b = 0;
  EXPECT_EQ(fx.extract(&b, 1, f).code, Errc::bad_state);
}

void expect_near_bars(const NavFrame& f, int tol) {
  // Frame column c covers source columns 20c..20c+19: bar (20c+10)/80; row r ~ source 20r+10.
  for (int r = 0; r < NavFrame::kHeight; ++r)
    for (int c = 0; c < NavFrame::kWidth; ++c) {
      const int expect = bars(20 * c + 10, 20 * r + 10);
      ASSERT_LE(std::abs(f.at(c, r) - expect), tol) << "at " << c << "," << r << " got " << int(f.at(c, r));
    }
}

TEST(FrameExtractor, MjpegDecodedAtOneEighthMatchesThePattern) {
  const std::vector<uint8_t> img = make_grey(640, 480, bars);
  for (bool colour : {true, false}) {
    const std::vector<uint8_t> jpeg = compress_jpeg(img, 640, 480, 90, colour);
    FrameExtractor fx;
    ASSERT_TRUE(fx.configure(kFourccMjpeg, 640, 480, 0, DecimateMode::pick, false).ok());
    EXPECT_EQ(fx.decoder().scale().den, 8);
    EXPECT_EQ(fx.decoder().out_width(), 80);
    EXPECT_EQ(fx.decoder().out_height(), 60);
    NavFrame f;
    ASSERT_TRUE(fx.extract(jpeg.data(), jpeg.size(), f).ok()) << fx.decoder().last_error();
    // At 1/8 a pixel is the mean of an 8x8 block: within a bar the pattern is smooth.
    expect_near_bars(f, 4);
  }
}

TEST(FrameExtractor, MjpegFullImageForRecording) {
  const std::vector<uint8_t> img = make_grey(320, 240, bars);
  const std::vector<uint8_t> jpeg = compress_jpeg(img, 320, 240, 95);
  FrameExtractor fx;
  ASSERT_TRUE(fx.configure(kFourccJpeg, 320, 240, 0, DecimateMode::pick, true).ok());
  NavFrame f;
  ASSERT_TRUE(fx.extract(jpeg.data(), jpeg.size(), f).ok());
  const GreyView full = fx.full_image();
  ASSERT_TRUE(full.valid());
  EXPECT_EQ(full.width, 320);
  EXPECT_EQ(full.height, 240);
  EXPECT_NEAR(full.at(100, 100), bars(100, 100), 4);
}

TEST(FrameExtractor, CorruptMjpegIsReportedNotDecoded) {
  const std::vector<uint8_t> img = make_grey(640, 480, bars);
  const std::vector<uint8_t> jpeg = compress_jpeg(img, 640, 480, 80);
  FrameExtractor fx;
  ASSERT_TRUE(fx.configure(kFourccMjpeg, 640, 480, 0, DecimateMode::pick, false).ok());
  NavFrame f;
  // Truncated in the middle of the scan.
  EXPECT_EQ(fx.extract(jpeg.data(), jpeg.size() / 2, f).code, Errc::corrupt);
  // Not a JPEG at all.
  std::vector<uint8_t> junk(5000, 0x55);
  EXPECT_EQ(fx.extract(junk.data(), junk.size(), f).code, Errc::corrupt);
  // Scan data overwritten with garbage after the headers.
  std::vector<uint8_t> bad = jpeg;
  for (size_t i = bad.size() / 3; i < bad.size() - 2; ++i) bad[i] = static_cast<uint8_t>(i * 7);
  EXPECT_EQ(fx.extract(bad.data(), bad.size(), f).code, Errc::corrupt);
  // A frame of another size than the stream's.
  const std::vector<uint8_t> small = compress_jpeg(make_grey(320, 240, bars), 320, 240, 80);
  EXPECT_EQ(fx.extract(small.data(), small.size(), f).code, Errc::corrupt);
  // And the decoder still works afterwards.
  EXPECT_TRUE(fx.extract(jpeg.data(), jpeg.size(), f).ok());
}

}  // namespace
}  // namespace lrnav::v4l2
