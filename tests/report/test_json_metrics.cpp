// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "firmware/report/json.h"
#include "firmware/report/metrics.h"

namespace lrnav::report {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(ReportJson, ParsesNestedValues) {
  Json j;
  std::string err;
  ASSERT_TRUE(parse_json(R"({"a": [1, -2.5e1, true, null], "s": "x\"y\u00e9", "o": {"k": false}})", j, err)) << err;
  ASSERT_EQ(j.type, Json::Type::object);
  const Json* a = j.find("a");
  ASSERT_TRUE(a && a->type == Json::Type::array && a->items.size() == 4);
  EXPECT_DOUBLE_EQ(a->items[1].num, -25);
  EXPECT_EQ(j.find("s")->str, "x\"y\xc3\xa9");
  EXPECT_EQ(j.find("o")->find("k")->type, Json::Type::boolean);
  EXPECT_EQ(j.find("missing"), nullptr);
}

TEST(ReportJson, ErrorsNameTheLine) {
  Json j;
  std::string err;
  EXPECT_FALSE(parse_json("{\n\"a\": 1,\n\"b\" 2}", j, err));
  EXPECT_EQ(err, "line 3: expected ':' after \"b\"");
  EXPECT_FALSE(parse_json("{\"a\": [1, 2", j, err));
  EXPECT_FALSE(parse_json("[1] x", j, err));
  EXPECT_FALSE(parse_json(std::string(100, '['), j, err));
  EXPECT_NE(err.find("deeper"), std::string::npos);
}

TEST(ReportMetrics, PinholeHeadingFromColumn) {
  EXPECT_NEAR(heading_from_column(15.5, 56), 0.0, 1e-12);
  // Vanishing point at the left edge: the robot is turned right by almost half the field.
  const double f = 16.0 / std::tan(28.0 * M_PI / 180.0);
  EXPECT_NEAR(heading_from_column(-0.5, 56), std::atan(16.0 / f) * 180.0 / M_PI, 1e-9);
  EXPECT_NEAR(heading_from_column(-0.5, 56), 28.0, 1e-9);
  EXPECT_LT(heading_from_column(20, 56), 0);
}

TEST(ReportMetrics, HeadingStatsCountErrorsAndSigns) {
  const std::vector<double> truth = {10, -10, 2, -6, kNaN, 7};
  const std::vector<double> est = {9, -12, -1, 6, 3, kNaN};
  const HeadingStats s = heading_stats(est, truth);
  EXPECT_EQ(s.n, 4u);
  EXPECT_DOUBLE_EQ(s.mean_abs, (1 + 2 + 3 + 12) / 4.0);
  EXPECT_EQ(s.sign_n, 3u);  // |truth| >= 5 with an estimate: 10, -10, -6
  EXPECT_DOUBLE_EQ(s.sign_ok, 2.0 / 3.0);
  EXPECT_NEAR(s.p95_abs, percentile({1, 2, 3, 12}, 0.95), 1e-12);
}

TEST(ReportMetrics, PercentileAndDistanceError) {
  EXPECT_DOUBLE_EQ(percentile({3, 1, 2}, 0.5), 2);
  EXPECT_DOUBLE_EQ(percentile({0, 10}, 0.95), 9.5);
  EXPECT_TRUE(std::isnan(percentile({}, 0.5)));
  const RelStats d = distance_stats({2.2, 5, 11, 1}, {2, 4, 12, 1.2});  // 12 and 1.2 outside [1.5, 10]
  EXPECT_EQ(d.n, 2u);
  EXPECT_NEAR(d.median, (0.1 + 0.25) / 2, 1e-12);
}

}  // namespace
}  // namespace lrnav::report
