// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>
#include <turbojpeg.h>

#include <string>
#include <vector>

#include "drivers/file/image_file.h"
#include "temp_dir.h"

namespace lrnav::drv {
namespace {

using test::gradient;
using test::pgm_p5;
using test::TempDir;

Status decode(const std::vector<uint8_t>& b, GreyImage& img, std::string& err, int mw = 32, int mh = 24) {
  return decode_pnm(b.data(), b.size(), "x.pgm", mw, mh, img, err);
}

TEST(PnmReader, ReadsBinaryGreyWithComments) {
  const auto px = gradient(40, 30);
  auto bytes = pgm_p5(40, 30, 255, px, "# a comment\n");
  GreyImage img;
  std::string err;
  ASSERT_TRUE(decode(bytes, img, err).ok()) << err;
  EXPECT_EQ(img.width, 40);
  EXPECT_EQ(img.height, 30);
  EXPECT_EQ(img.px, px);
}

TEST(PnmReader, ScalesOtherMaxvalsAnd16BitSamples) {
  std::vector<uint8_t> px(32 * 24, 15);
  px[0] = 0;
  px[1] = 7;
  GreyImage img;
  std::string err;
  ASSERT_TRUE(decode(pgm_p5(32, 24, 15, px), img, err).ok()) << err;
  EXPECT_EQ(img.px[0], 0);
  EXPECT_EQ(img.px[1], 119);  // 7 * 255 / 15 = 119
  EXPECT_EQ(img.px[2], 255);
  // 16-bit, big-endian: 0x8000 of 65535 -> 128.
  std::vector<uint8_t> px16;
  for (int i = 0; i < 32 * 24; ++i) { px16.push_back(0x80); px16.push_back(0x00); }
  ASSERT_TRUE(decode(pgm_p5(32, 24, 65535, px16), img, err).ok()) << err;
  EXPECT_EQ(img.px[5], 128);
}

TEST(PnmReader, ReadsAsciiPgmAndColourPpm) {
  std::string p2 = "P2\n32 24\n255\n";
  for (int i = 0; i < 32 * 24; ++i) p2 += std::to_string(i % 256) + (i % 16 == 15 ? "\n" : " ");
  GreyImage img;
  std::string err;
  ASSERT_TRUE(decode(std::vector<uint8_t>(p2.begin(), p2.end()), img, err).ok()) << err;
  EXPECT_EQ(img.px[300], 300 % 256);
  std::string p6 = "P6 32 24 255\n";
  std::vector<uint8_t> b(p6.begin(), p6.end());
  for (int i = 0; i < 32 * 24; ++i) { b.push_back(255); b.push_back(0); b.push_back(0); }
  ASSERT_TRUE(decode(b, img, err).ok()) << err;
  EXPECT_EQ(img.px[0], rgb_to_grey(255, 0, 0));
}

TEST(PnmReader, RejectsCorruptFilesNamingFileAndProblem) {
  const auto px = gradient(32, 24);
  struct Case {
    std::vector<uint8_t> bytes;
    const char* needle;
  };
  auto truncated = pgm_p5(32, 24, 255, px);
  truncated.resize(truncated.size() - 10);
  std::vector<uint8_t> over(32 * 24, 200);
  const std::string ascii_short = "P2\n32 24\n255\n1 2 3\n";
  const std::string ascii_big = "P2\n32 24\n100\n" + std::string("101 ") + std::string(32 * 24 * 2, ' ');
  const std::vector<Case> cases = {
      {truncated, "truncated"},
      {pgm_p5(32, 24, 255, {}), "truncated"},
      {{'P', '5'}, "width and height missing"},
      {{'P', '7', '\n'}, "bad header"},
      {{'G', 'I', 'F'}, "bad header"},
      {pgm_p5(32, 24, 0, px), "bad maxval 0"},
      {pgm_p5(32, 24, 70000, px), "bad maxval 70000"},
      {pgm_p5(16, 12, 255, gradient(16, 12)), "too small: 16x12, need at least 32x24"},
      {pgm_p5(0, 24, 255, px), "out of range"},
      {pgm_p5(99999, 24, 255, px), "out of range"},
      {pgm_p5(32, 24, 100, over), "exceeds maxval"},
      {std::vector<uint8_t>(ascii_short.begin(), ascii_short.end()), "truncated"},
      {std::vector<uint8_t>(ascii_big.begin(), ascii_big.end()), "exceeds maxval"},
      {{'P', '5', '\n', '3', '2', 'x', ' ', '2', '4'}, "width and height missing or malformed"},
  };
  for (const Case& c : cases) {
    GreyImage img;
    std::string err;
    EXPECT_FALSE(decode(c.bytes, img, err).ok()) << c.needle;
    EXPECT_NE(err.find("x.pgm"), std::string::npos) << err;
    EXPECT_NE(err.find(c.needle), std::string::npos) << "expected '" << c.needle << "' in: " << err;
  }
}

std::vector<uint8_t> encode_jpeg(int w, int h, bool colour, int quality = 90) {
  std::vector<uint8_t> px(static_cast<size_t>(w * h * (colour ? 3 : 1)));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const uint8_t v = static_cast<uint8_t>(x < w / 2 ? 60 : 190);
      if (colour) {
        uint8_t* p = &px[static_cast<size_t>((y * w + x) * 3)];
        p[0] = v; p[1] = v; p[2] = v;
      } else {
        px[static_cast<size_t>(y * w + x)] = v;
      }
    }
  tjhandle tj = tjInitCompress();
  unsigned char* out = nullptr;
  unsigned long size = 0;
  const int rc = tjCompress2(tj, px.data(), w, 0, h, colour ? TJPF_RGB : TJPF_GRAY, &out, &size,
                             colour ? TJSAMP_420 : TJSAMP_GRAY, quality, 0);
  std::vector<uint8_t> bytes;
  if (rc == 0) bytes.assign(out, out + size);
  tjFree(out);
  tjDestroy(tj);
  return bytes;
}

TEST(JpegReader, DecodesAtTheSmallestDctScaleStillAtLeastTheFrame) {
  const auto grey = encode_jpeg(640, 480, false);
  ASSERT_FALSE(grey.empty());
  GreyImage img;
  std::string err;
  ASSERT_TRUE(decode_jpeg(grey.data(), grey.size(), "a.jpg", 32, 24, img, err).ok()) << err;
  EXPECT_EQ(img.width, 80);  // 1/8 scale
  EXPECT_EQ(img.height, 60);
  EXPECT_NEAR(img.px[5 * 80 + 10], 60, 6);
  EXPECT_NEAR(img.px[5 * 80 + 70], 190, 6);
  // 160x120 for a 32x24 frame: 1/4 would be 40x30 (>= 32x24), 1/8 would be 20x15 (too small).
  const auto small = encode_jpeg(160, 120, true);
  ASSERT_TRUE(decode_jpeg(small.data(), small.size(), "b.jpg", 32, 24, img, err).ok()) << err;
  EXPECT_EQ(img.width, 40);
  EXPECT_EQ(img.height, 30);
  EXPECT_NEAR(img.px[3 * 40 + 35], 190, 8) << "colour decoded to grey";
  // For a 64x48 frame the same file decodes at 1/2.
  ASSERT_TRUE(decode_jpeg(small.data(), small.size(), "b.jpg", 64, 48, img, err).ok()) << err;
  EXPECT_EQ(img.width, 80);
}

TEST(JpegReader, RejectsTruncatedCorruptAndSmallJpegs) {
  const auto good = encode_jpeg(160, 120, false);
  auto truncated = good;
  truncated.resize(good.size() / 2);
  GreyImage img;
  std::string err;
  EXPECT_FALSE(decode_jpeg(truncated.data(), truncated.size(), "t.jpg", 32, 24, img, err).ok());
  EXPECT_NE(err.find("t.jpg"), std::string::npos) << err;
  EXPECT_NE(err.find("JPEG"), std::string::npos) << err;
  std::vector<uint8_t> junk = {0xFF, 0xD8, 0xFF, 0x00, 1, 2, 3, 4, 5};
  EXPECT_FALSE(decode_jpeg(junk.data(), junk.size(), "j.jpg", 32, 24, img, err).ok());
  EXPECT_NE(err.find("j.jpg"), std::string::npos) << err;
  const auto tiny = encode_jpeg(16, 16, false);
  EXPECT_FALSE(decode_jpeg(tiny.data(), tiny.size(), "s.jpg", 32, 24, img, err).ok());
  EXPECT_NE(err.find("too small"), std::string::npos) << err;
}

TEST(ReadImage, PicksTheDecoderByContentAndReportsMissingFiles) {
  TempDir dir;
  const auto jpg = encode_jpeg(160, 120, false);
  const std::string jpeg_named_pgm = dir.write("really_a_jpeg.pgm", jpg);
  GreyImage img;
  std::string err;
  ASSERT_TRUE(read_image(jpeg_named_pgm, 32, 24, img, err).ok()) << err;
  EXPECT_EQ(img.width, 40);
  EXPECT_FALSE(read_image(dir.file("missing.pgm"), 32, 24, img, err).ok());
  EXPECT_NE(err.find("missing.pgm"), std::string::npos);
  EXPECT_NE(err.find("cannot open"), std::string::npos) << err;
  const std::string empty = dir.write("empty.pgm", std::vector<uint8_t>{});
  EXPECT_FALSE(read_image(empty, 32, 24, img, err).ok());
  EXPECT_NE(err.find("empty file"), std::string::npos) << err;
  Frame32 f;
  const std::string p = dir.write("ok.pgm", pgm_p5(160, 120, 255, gradient(160, 120)));
  ASSERT_TRUE(load_frame(p, DecimateMode::pick, f, err).ok()) << err;
  EXPECT_EQ(f.at(0, 0), gradient(160, 120)[2 * 160 + 2]) << "pick: column 5c+2, row 5r+2";
}

}  // namespace
}  // namespace lrnav::drv
