// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "core/calibration.h"

namespace lrnav {
namespace {

Status parse(const std::string& text, Calibration& c, CalibrationError& e) {
  return parse_calibration(text.data(), text.size(), c, e);
}

void expect_equal(const Calibration& a, const Calibration& b) {
  EXPECT_FLOAT_EQ(a.hfov_deg, b.hfov_deg);
  for (int i = 0; i < kMeasures; ++i) {
    EXPECT_FLOAT_EQ(a.model[i].gain, b.model[i].gain) << i;
    EXPECT_FLOAT_EQ(a.model[i].offset, b.model[i].offset) << i;
    EXPECT_FLOAT_EQ(a.model[i].variance, b.model[i].variance) << i;
    EXPECT_FLOAT_EQ(a.rel_sd[i], b.rel_sd[i]) << i;
  }
  EXPECT_FLOAT_EQ(a.filter.sigma_u_theta, b.filter.sigma_u_theta);
  EXPECT_FLOAT_EQ(a.filter.sigma_u_d, b.filter.sigma_u_d);
  EXPECT_FLOAT_EQ(a.filter.d0_m, b.filter.d0_m);
  EXPECT_FLOAT_EQ(a.filter.sd_theta0, b.filter.sd_theta0);
  EXPECT_FLOAT_EQ(a.filter.sd_d0, b.filter.sd_d0);
  EXPECT_FLOAT_EQ(a.filter.gate_sigma, b.filter.gate_sigma);
  EXPECT_FLOAT_EQ(a.filter.outlier_sigma, b.filter.outlier_sigma);
  EXPECT_FLOAT_EQ(a.filter.outlier_floor_deg, b.filter.outlier_floor_deg);
}

TEST(Calibration, WriteThenParseRoundTrips) {
  Calibration c = default_calibration();
  c.hfov_deg = 61.25f;
  c[MeasureId::col_vp] = {1.0625f, -0.3f, 17.5f};
  c[MeasureId::dist_jeffrey] = {-123.456f, 9.75f, 3.0e-3f};
  c.rel_sd[index_of(MeasureId::dist_ttc)] = 0.35f;
  c.filter.sigma_u_theta = 0.123456789f;
  char buf[4096];
  const size_t n = write_calibration(c, buf, sizeof buf);
  ASSERT_GT(n, 0u);
  Calibration back;
  CalibrationError e;
  ASSERT_TRUE(parse(std::string(buf, n), back, e).ok()) << e.line << ": " << e.what;
  expect_equal(c, back);
  EXPECT_EQ(write_calibration(c, buf, 16), 0u) << "too small a buffer is refused";
}

TEST(Calibration, CommentsBlankLinesAndPartialFiles) {
  Calibration c = default_calibration();
  CalibrationError e;
  ASSERT_TRUE(parse("# only a comment\n\n   \r\ncol_phase.variance = 2.5   # trailing comment\r\n", c, e).ok());
  EXPECT_FLOAT_EQ(c[MeasureId::col_phase].variance, 2.5f);
  EXPECT_FLOAT_EQ(c.hfov_deg, default_calibration().hfov_deg) << "keys not given keep their value";
  ASSERT_TRUE(parse("", c, e).ok());
  ASSERT_TRUE(parse("hfov_deg=70", c, e).ok()) << "no spaces, no final newline";
  EXPECT_FLOAT_EQ(c.hfov_deg, 70.0f);
}

TEST(Calibration, BadLinesAreRejectedWithTheirLineNumber) {
  struct Case {
    const char* text;
    int line;
    const char* what;
  } cases[] = {
      {"hfov_deg = 56\nnonsense\n", 2, "expected 'key = value'"},
      {"\n\ncol_phase.gain = 1\nbogus.gain = 2\n", 4, "unknown key"},
      {"col_phase.wibble = 2\n", 1, "unknown key"},
      {"col_phase.gain = 1\ncol_phase.gain = 2\n", 2, "duplicate key"},
      {"col_phase.gain = 1.0x\n", 1, "value is not a finite number"},
      {"col_phase.gain = nan\n", 1, "value is not a finite number"},
      {"col_phase.gain = inf\n", 1, "value is not a finite number"},
      {"col_phase.gain =\n", 1, "value is not a finite number"},
      {"col_phase.variance = 0\n", 1, "value must be positive"},
      {"dist_ttc.variance = -1\n", 1, "value must be positive"},
      {"dist_ttc.rel_sd = -0.1\n", 1, "value must not be negative"},
      {"hfov_deg = 200\n", 1, "hfov_deg must be in (10, 170)"},
      {" = 3\n", 1, "missing key before '='"},
      {"filter.sigma_u_theta = 0\n", 1, "value must be positive"},
      {"filter.gate_sigma = -1\n", 1, "value must not be negative"},
  };
  for (const Case& k : cases) {
    Calibration c = default_calibration();
    CalibrationError e;
    EXPECT_EQ(parse(k.text, c, e).code, Errc::invalid_argument) << k.text;
    EXPECT_EQ(e.line, k.line) << k.text;
    EXPECT_STREQ(e.what, k.what) << k.text;
  }
  Calibration c;
  CalibrationError e;
  const char nul[] = "hfov_deg = 5\0 6\n";
  EXPECT_FALSE(parse_calibration(nul, sizeof nul - 1, c, e).ok());
  EXPECT_EQ(e.line, 1);
}

TEST(Calibration, ShippedDefaultFileEqualsTheBuiltInDefaults) {
  std::ifstream in(LRNAV_SOURCE_DIR "/firmware/calibration/default-56deg.cal", std::ios::binary);
  ASSERT_TRUE(in) << "firmware/calibration/default-56deg.cal is missing";
  std::stringstream ss;
  ss << in.rdbuf();
  Calibration c;  // start from the plain struct defaults, not default_calibration()
  CalibrationError e;
  ASSERT_TRUE(parse(ss.str(), c, e).ok()) << "line " << e.line << ": " << e.what;
  expect_equal(c, default_calibration());
}

TEST(Calibration, PinholeHeading) {
  EXPECT_NEAR(pinhole_heading_deg(15.5f, 56.0f), 0.0f, 1e-6f);
  // The render set's README: yaw -20 deg puts the vanishing point at column 134.2623 of 160.
  EXPECT_NEAR(pinhole_heading_deg((134.2623f - 2.0f) / 5.0f, 56.0f), -20.0f, 1e-3f);
  EXPECT_NEAR(pinhole_heading_deg(-0.5f, 56.0f), 28.0f, 1e-4f);
  EXPECT_NEAR(pinhole_heading_deg(31.5f, 56.0f), -28.0f, 1e-4f);
}

}  // namespace
}  // namespace lrnav
