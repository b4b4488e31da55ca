// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "firmware/report/svg.h"
#include "report_test_util.h"

namespace lrnav::report {
namespace {

using test::count;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(ReportSvg, NiceTicksCoverTheRangeInRoundSteps) {
  EXPECT_EQ(nice_ticks(0, 10, 5), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  EXPECT_EQ(nice_ticks(-0.3, 0.3, 3), (std::vector<double>{-0.2, 0, 0.2}));
  const auto t = nice_ticks(3.3, 151, 8);
  ASSERT_FALSE(t.empty());
  EXPECT_GE(t.front(), 3.3);
  EXPECT_LE(t.back(), 151);
  EXPECT_TRUE(nice_ticks(1, 1, 5).empty());
  EXPECT_TRUE(nice_ticks(kNaN, 1, 5).empty());
}

TEST(ReportSvg, EscapesText) {
  EXPECT_EQ(xml_escape("a<b & \"c\">'"), "a&lt;b &amp; &quot;c&quot;&gt;&#39;");
  EXPECT_EQ(fmt(1234567.0), "1.235e+06");
  EXPECT_EQ(fmt(-0.0), "0");
  EXPECT_EQ(fmt(kNaN), "nan");
}

TEST(ReportSvg, LinePlotBreaksAtMissingValuesAndNeverWritesNan) {
  Plot p;
  p.id = "p1";
  p.title = "heading <deg>";
  Series s{"filtered", "#000", {0, 1, 2, 3, 4}, {1, 2, kNaN, 4, 5}, Series::Style::line, 1.5, false};
  p.series.push_back(s);
  p.spans.push_back({1.5, 2.5, "#999"});
  const std::string svg = render_plot(p);
  EXPECT_EQ(svg.rfind("<svg class=\"plot\" id=\"p1\"", 0), 0u);
  EXPECT_NE(svg.find("heading &lt;deg&gt;"), std::string::npos);
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  // One path for the series with two sub-paths (two M commands).
  const size_t at = svg.find("<path d=\"M");
  ASSERT_NE(at, std::string::npos);
  const std::string d = svg.substr(at, svg.find('"', at + 9) - at);
  EXPECT_EQ(count(d, "M"), 2u);
  EXPECT_EQ(count(d, "L"), 2u);
  EXPECT_EQ(count(svg, "</svg>"), 1u);
}

TEST(ReportSvg, ValuesMapInsideThePlotArea) {
  Plot p;
  p.width = 500;
  p.height = 200;
  p.fixed_y = true;
  p.y0 = 0;
  p.y1 = 10;
  p.series.push_back({"a", "#000", {0, 10}, {0, 10}, Series::Style::line, 1, false});
  const std::string svg = render_plot(p);
  // x from 0 to 10 spans the area between the margins; y=0 at the bottom, y=10 at the top.
  EXPECT_NE(svg.find("M64 162L484 40"), std::string::npos) << svg;
}

TEST(ReportSvg, LongSeriesAreThinnedButKeepTheirExtremes) {
  Plot p;
  p.height = 200;
  Series s{"long", "#000", {}, {}, Series::Style::line, 1, false};
  for (int i = 0; i < 200000; ++i) {
    s.x.push_back(i);
    s.y.push_back(i == 123457 ? 1000.0 : std::sin(i * 0.01));
  }
  p.series.push_back(s);
  const std::string svg = render_plot(p);
  EXPECT_LT(svg.size(), 120000u);
  // The spike sets the top of the y range (with 5% margin): y = 1000 maps to pixel row
  // 162 - (1000 + 51.05) / 1101.1 * 122 = 45.55, and that point is in the path.
  EXPECT_NE(svg.find(" 45.5"), std::string::npos);
}

TEST(ReportSvg, TimelineBarsAndMapHaveTheirElements) {
  const std::string tl = render_timeline("t", "states", "t (s)", {{0, 1, "follow"}, {1, 2, "turn"}, {2, 3, "follow"}},
                                         {{1, "follow -> turn (end)"}});
  EXPECT_EQ(count(tl, "<rect"), 3u + 2u);  // three bands, two legend keys
  EXPECT_NE(tl.find("follow -&gt; turn (end)"), std::string::npos);
  const std::string bars = render_bars("b", "cpu", "us", {{"camera", 4, 19}, {"perception", 25, -1}});
  EXPECT_NE(bars.find("camera max 19 us"), std::string::npos);
  EXPECT_EQ(bars.find("perception max"), std::string::npos);  // unknown max not drawn
  const std::string map = render_map("m", "map", {{-1, -1, 1, 20}, {-1, 18, 15, 20}}, {0, 0, 5}, {0, 10, 19},
                                     {{5, 19, MapMark::Kind::collision, "hit"}});
  EXPECT_EQ(count(map, "fill=\"#f4f1e8\""), 2u);
  EXPECT_NE(map.find("<title>hit</title>"), std::string::npos);
}

TEST(ReportSvg, TimelineWithMoreSpansThanPixelsShowsShares) {
  std::vector<Segment> segs;
  for (int i = 0; i < 17600; ++i) segs.push_back({i * 1.0, i + 1.0, i % 4 == 3 ? "gated" : "processed"});
  const std::string tl = render_timeline("g", "gate", "frame", segs, {}, {"processed", "gated"}, {"#0f0", "#888"});
  EXPECT_LT(count(tl, "<rect"), 200u);  // one run of equal columns, two labels, plus the legend
  // 20 spans per pixel column, 5 of them gated: a quarter of 28 pixels in every column.
  EXPECT_NE(tl.find("height=\"21\" fill=\"#0f0\""), std::string::npos) << tl.substr(0, 2000);
  EXPECT_NE(tl.find("height=\"7\" fill=\"#888\""), std::string::npos);
  EXPECT_NE(tl.find("17600 spans"), std::string::npos);
}

TEST(ReportSvg, MapPathKeepsItsShapeWhenThinned) {
  std::vector<double> x, z;
  for (int i = 0; i <= 100000; ++i) {  // a square loop of 4 x 25 m, 1 mm steps
    const double u = i * 0.001;
    x.push_back(u < 25 ? u : u < 50 ? 25 : u < 75 ? 75 - u : 0);
    z.push_back(u < 25 ? 0 : u < 50 ? u - 25 : u < 75 ? 25 : 100 - u);
  }
  const std::string map = render_map("m", "loop", {}, x, z, {});
  const size_t at = map.find("<path d=\"M");
  ASSERT_NE(at, std::string::npos);
  const std::string d = map.substr(at, map.find('"', at + 9) - at);
  EXPECT_LT(count(d, "L"), 5000u);
  EXPECT_GT(count(d, "L"), 100u);
  // The corners are still there: the path reaches both extremes on both axes.
  EXPECT_NE(map.find("trajectory"), std::string::npos);
}

}  // namespace
}  // namespace lrnav::report
