// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "drivers/v4l2/format_choice.h"
#include "tests/v4l2/fake_v4l2_device.h"

namespace lrnav::v4l2 {
namespace {

using testing::FakeV4l2Device;
using testing::make_format;

std::unique_ptr<DeviceOffer> enumerate(FakeV4l2Device& dev) {
  auto offer = std::make_unique<DeviceOffer>();
  EXPECT_TRUE(dev.open("/dev/fake").ok());
  EXPECT_TRUE(enumerate_device(dev, *offer).ok());
  return offer;
}

TEST(FormatChoice, FollowsThePreferenceOrder) {
  FakeV4l2Device dev;
  dev.formats = {make_format(kFourccMjpeg, {{640, 480}}), make_format(kFourccYuyv, {{640, 480}}),
                 make_format(kFourccGrey, {{640, 480}})};
  auto offer = enumerate(dev);
  ASSERT_EQ(offer->n_formats, 3);
  FormatRequest req;  // GREY, YUYV, MJPG
  Result<FormatChoice> c = choose_format(*offer, req);
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c->fourcc, kFourccGrey);
  req.formats = {kFourccMjpeg, kFourccYuyv, 0, 0};
  req.n_formats = 2;
  c = choose_format(*offer, req);
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c->fourcc, kFourccMjpeg);
}

TEST(FormatChoice, SkipsUnofferedFormatsAndPicksTheNearestSize) {
  FakeV4l2Device dev;
  dev.formats = {make_format(fourcc('U', 'Y', 'V', 'Y'), {{640, 480}}),
                 make_format(kFourccYuyv, {{1280, 720}, {320, 240}, {640, 360}, {800, 600}})};
  auto offer = enumerate(dev);
  FormatRequest req;
  Result<FormatChoice> c = choose_format(*offer, req);
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c->fourcc, kFourccYuyv);
  EXPECT_EQ(c->width, 640u);  // |640-640|+|360-480| = 120 beats 800x600 (280) and 320x240 (560)
  EXPECT_EQ(c->height, 360u);
}

TEST(FormatChoice, NeverBelowTheFrameSize) {
  FakeV4l2Device dev;
  dev.formats = {make_format(kFourccGrey, {{16, 12}, {31, 24}}), make_format(kFourccYuyv, {{160, 120}})};
  auto offer = enumerate(dev);
  FormatRequest req;
  req.width = 32;
  req.height = 24;
  Result<FormatChoice> c = choose_format(*offer, req);
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c->fourcc, kFourccYuyv);  // GREY exists but only smaller than 32x24
  EXPECT_EQ(c->width, 160u);
}

TEST(FormatChoice, NothingAcceptableIsNotSupported) {
  FakeV4l2Device dev;
  dev.formats = {make_format(fourcc('R', 'G', 'B', '3'), {{640, 480}}), make_format(fourcc('N', 'V', '1', '2'), {{640, 480}})};
  auto offer = enumerate(dev);
  Result<FormatChoice> c = choose_format(*offer, FormatRequest{});
  EXPECT_EQ(c.status().code, Errc::not_supported);
  char text[256] = {};
  describe_formats(*offer, text, sizeof text);
  EXPECT_NE(std::string(text).find("RGB3 640x480"), std::string::npos) << text;
  EXPECT_NE(std::string(text).find("NV12 640x480"), std::string::npos) << text;
}

TEST(FormatChoice, MalformedRequestIsInvalid) {
  DeviceOffer offer;
  FormatRequest req;
  req.n_formats = 0;
  EXPECT_EQ(choose_format(offer, req).status().code, Errc::invalid_argument);
  req = FormatRequest{};
  req.width = 8;
  EXPECT_EQ(choose_format(offer, req).status().code, Errc::invalid_argument);
}

TEST(FormatChoice, IntervalNearestTheRequestedRate) {
  FakeV4l2Device dev;
  dev.formats = {make_format(kFourccYuyv, {{640, 480}}, {{1, 30}, {1, 25}, {1, 15}, {1, 5}})};
  auto offer = enumerate(dev);
  FormatRequest req;
  req.fps = 14;
  Result<FormatChoice> c = choose_format(*offer, req);
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c->interval.num, 1u);
  EXPECT_EQ(c->interval.den, 15u);
  req.fps = 0;  // keep the device's rate
  c = choose_format(*offer, req);
  EXPECT_EQ(c->interval.den, 0u);
}

TEST(FormatChoice, StepwiseRangeClampsAndAligns) {
  DeviceOffer offer;
  offer.n_formats = 1;
  offer.formats[0].fourcc = kFourccGrey;
  offer.formats[0].n_sizes = 1;
  offer.n_sizes = 1;
  SizeOffer& s = offer.sizes[0];
  s.stepwise = true;
  s.width = 48;
  s.height = 32;
  s.max_width = 600;
  s.max_height = 400;
  s.step_width = 16;
  s.step_height = 8;
  Result<FormatChoice> c = choose_format(offer, FormatRequest{});
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c->width, 592u);   // 640 clamped to 600, aligned down to 48 + 16k
  EXPECT_EQ(c->height, 400u);
}

TEST(FormatChoice, FourccNamesAndParsing) {
  EXPECT_STREQ(fourcc_name(kFourccMjpeg).s, "MJPG");
  uint32_t code = 0;
  EXPECT_TRUE(parse_fourcc("mjpeg", code));
  EXPECT_EQ(code, kFourccMjpeg);
  EXPECT_TRUE(parse_fourcc("YUYV", code));
  EXPECT_EQ(code, kFourccYuyv);
  EXPECT_FALSE(parse_fourcc("RGB3", code));
  EXPECT_FALSE(parse_fourcc("", code));
}

}  // namespace
}  // namespace lrnav::v4l2
