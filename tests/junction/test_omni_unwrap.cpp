// SPDX-License-Identifier: MIT
// Unwrapping a synthetic catadioptric image, and the column entropy of a strip.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/omni_unwrap.h"
#include "core/strip_entropy.h"

namespace lrnav {
namespace {

constexpr float kPi = 3.14159265358979f;

// 240x200 image, ring centred at (121.5, 98) from radius 20 to 90. Pixel value encodes the
// azimuth (clockwise from up, in 1.5-degree steps: 0..239) or the radius (radius*2).
std::vector<uint8_t> catadioptric(bool radial) {
  std::vector<uint8_t> img(240 * 200, 0);
  for (int y = 0; y < 200; ++y) {
    for (int x = 0; x < 240; ++x) {
      const float dx = static_cast<float>(x) - 121.5f, dy = static_cast<float>(y) - 98.0f;
      const float rho = std::sqrt(dx * dx + dy * dy);
      float az = std::atan2(dx, -dy) * 180.0f / kPi;
      if (az < 0) az += 360.0f;
      img[static_cast<size_t>(y * 240 + x)] =
          static_cast<uint8_t>(radial ? std::min(255.0f, 2.0f * rho) : std::fmod(az / 1.5f, 240.0f));
    }
  }
  return img;
}

TEST(OmniUnwrap, ColumnsAreAzimuthsFromTheHeading) {
  const std::vector<uint8_t> img = catadioptric(false);
  const GreyView v{img.data(), 240, 200, 240, 1};
  OmniMirror m{121.5f, 98.0f, 20.0f, 90.0f, 30.0f, false};
  Frame<360, 60> strip;
  ASSERT_TRUE(omni_unwrap(v, m, OmniSampling::nearest, strip).ok());
  for (int c : {0, 45, 100, 179, 180, 250, 300, 359}) {
    // Column c looks at c + 0.5 - 180 degrees from the heading, which is 30 degrees in the image.
    const float az = std::fmod(30.0f + static_cast<float>(c) + 0.5f - 180.0f + 720.0f, 360.0f);
    if (az < 3.0f || az > 357.0f) continue;  // the code wraps there
    for (int r : {0, 30, 59}) EXPECT_NEAR(strip.at(c, r), az / 1.5f, 2.0f) << "column " << c << " row " << r;
  }
  // Mirrored: the azimuth runs the other way.
  m.mirrored = true;
  ASSERT_TRUE(omni_unwrap(v, m, OmniSampling::bilinear, strip).ok());
  const float az = std::fmod(30.0f - (100.5f - 180.0f) + 720.0f, 360.0f);
  EXPECT_NEAR(strip.at(100, 30), az / 1.5f, 2.0f);
}

TEST(OmniUnwrap, RowsRunFromOuterToInnerRadius) {
  const std::vector<uint8_t> img = catadioptric(true);
  const GreyView v{img.data(), 240, 200, 240, 1};
  const OmniMirror m{121.5f, 98.0f, 20.0f, 90.0f, 0.0f, false};
  Frame<180, 30> strip;
  ASSERT_TRUE(omni_unwrap(v, m, OmniSampling::bilinear, strip).ok());
  for (int r = 0; r < 30; ++r) {
    const float rho = 90.0f - (static_cast<float>(r) + 0.5f) * 70.0f / 30.0f;
    for (int c : {0, 44, 90, 135, 179}) EXPECT_NEAR(strip.at(c, r), 2.0f * rho, 2.0f) << "row " << r;
  }
}

TEST(OmniUnwrap, RingOutsideTheImageIsAnError) {
  const std::vector<uint8_t> img = catadioptric(true);
  const GreyView v{img.data(), 240, 200, 240, 1};
  Frame<164, 24> strip;
  EXPECT_EQ(omni_unwrap(v, OmniMirror{121.5f, 98.0f, 20.0f, 110.0f, 0.0f, false}, OmniSampling::nearest, strip).code,
            Errc::invalid_argument);
  EXPECT_EQ(omni_unwrap(v, OmniMirror{121.5f, 98.0f, 50.0f, 40.0f, 0.0f, false}, OmniSampling::nearest, strip).code,
            Errc::invalid_argument);
  EXPECT_EQ(omni_unwrap(GreyView{}, OmniMirror{121.5f, 98.0f, 20.0f, 90.0f, 0.0f, false}, OmniSampling::nearest, strip).code,
            Errc::invalid_argument);
}

TEST(StripEntropy, WindowRoundTheCircleAndAzimuths) {
  // 120x30 strip: columns 0..9 textured (they wrap with 110..119 in a 20-column window).
  std::vector<uint8_t> px(120 * 30, 90);
  for (int y = 0; y < 30; ++y) {
    for (int x = 0; x < 10; ++x) px[static_cast<size_t>(y * 120 + x)] = static_cast<uint8_t>((x * 53 + y * 29) % 200);
  }
  const GreyView v{px.data(), 120, 30, 120, 1};
  std::vector<float> e(120);
  for (StripMeasure m : {StripMeasure::grey, StripMeasure::gradient}) {
    ASSERT_TRUE(strip_column_entropy(v, 20, m, e.data(), 120).ok());
    EXPECT_GT(e[115], 0.5f);  // sees columns 105..124 = 105..119, 0..4
    EXPECT_GT(e[3], 0.5f);
    EXPECT_EQ(e[60], 0.0f);
  }
  EXPECT_EQ(strip_column_entropy(v, 0, StripMeasure::grey, e.data(), 120).code, Errc::invalid_argument);
  EXPECT_EQ(strip_column_entropy(v, 20, StripMeasure::grey, e.data(), 100).code, Errc::invalid_argument);
  EXPECT_NEAR(strip_column_azimuth_deg(180, 360), 0.5f, 1e-4f);
  EXPECT_NEAR(strip_column_azimuth_deg(0, 360), 180.5f, 1e-4f);
  EXPECT_NEAR(strip_column_azimuth_deg(179, 360), 359.5f, 1e-4f);
}

}  // namespace
}  // namespace lrnav
