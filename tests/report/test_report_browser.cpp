// SPDX-License-Identifier: MIT
// The report page opened in headless Chromium (Debian's chromium, driven over the DevTools
// protocol by browser_check.py): the SVG plots lay out with non-zero size, the inline PNG
// frames decode, no network request is made and no CSP violation logged; a screenshot is
// saved to <build>/tests/report/report-screenshot.png. Skips when chromium or python3 is
// missing. The checker itself is shown to catch a page that fetches something.
#include <gtest/gtest.h>

#include <string>

#include "report_test_util.h"

namespace lrnav::report {
namespace {

using test::TempDir;

const std::string kData = LRNAV_REPORT_DATA;

bool have_browser(std::string& why) {
  if (test::run("command -v python3").status != 0) {
    why = "python3 not found";
    return false;
  }
  if (test::run("command -v chromium").status != 0) {
    why = "chromium not found (apt-get install chromium; listed in scripts/test-packages.txt)";
    return false;
  }
  return true;
}

test::RunResult check(const std::string& html, const std::string& shot, const std::string& extra) {
  return test::run("python3 " + std::string(LRNAV_REPORT_BROWSER_CHECK) + " --html " + html + " --screenshot " + shot +
                   " " + extra);
}

TEST(ReportBrowser, PlotsRenderFramesDecodeAndNothingIsFetched) {
  std::string why;
  if (!have_browser(why)) GTEST_SKIP() << why;
  TempDir d("browser");
  test::write_corridor_frames(d.path(), 60);
  test::write_text(d / "truth.csv", test::read_text(kData + "/truth.csv"));
  const std::string page = d / "report.html";
  const test::RunResult r = test::lrnav("report " + kData + "/replay.csv " + kData + "/sim.csv " + kData +
                                        "/flight.csv --frames " + d.path() + " --world " + kData +
                                        "/world_l.toml --summary " + kData + "/summary.json -o " + page);
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string shot = std::string(LRNAV_BINARY_DIR) + "/tests/report/report-screenshot.png";
  const test::RunResult c = check(page, shot, "--min-plots 18 --min-frames 6");
  if (c.status == 77) GTEST_SKIP() << c.out;
  EXPECT_EQ(c.status, 0) << c.out;
  EXPECT_NE(c.out.find("6 inline images, 0 failed to decode"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("(0 other than the page and data: URIs)"), std::string::npos) << c.out;
  const std::string png = test::read_text(shot);
  ASSERT_GT(png.size(), 20000u) << "screenshot too small to show anything";
  EXPECT_EQ(png.compare(1, 3, "PNG"), 0);
  std::printf("screenshot: %s\n%s", shot.c_str(), c.out.c_str());
}

TEST(ReportBrowser, DamagedInputPageShowsItsNotes) {
  std::string why;
  if (!have_browser(why)) GTEST_SKIP() << why;
  TempDir d("browser-bad");
  const std::string page = d / "bad.html";
  const test::RunResult r =
      test::lrnav("report " + kData + "/bad_truncated_replay.csv " + kData + "/bad_mixed.csv -o " + page);
  ASSERT_EQ(r.status, 0) << r.out;
  const test::RunResult c = check(page, d / "bad.png", "--min-plots 6 --expect-notes");
  if (c.status == 77) GTEST_SKIP() << c.out;
  EXPECT_EQ(c.status, 0) << c.out;
}

TEST(ReportBrowser, TheCheckerCatchesAFetchAndAnEmptyPlot) {
  std::string why;
  if (!have_browser(why)) GTEST_SKIP() << why;
  TempDir d("browser-neg");
  // No CSP: the browser tries the request, the network domain sees it.
  test::write_text(d / "fetch.html",
                   "<!DOCTYPE html><html><body><svg class=\"plot\" width=\"100\" height=\"50\"><rect width=\"10\" "
                   "height=\"10\"/></svg><img src=\"http://127.0.0.1:9/x.png\"></body></html>");
  test::RunResult c = check(d / "fetch.html", d / "a.png", "");
  if (c.status == 77) GTEST_SKIP() << c.out;
  EXPECT_EQ(c.status, 1) << c.out;
  EXPECT_NE(c.out.find("FAIL: network request: http://127.0.0.1:9/x.png"), std::string::npos) << c.out;
  // With the report's CSP the fetch is blocked, and the violation is reported.
  test::write_text(d / "csp.html",
                   "<!DOCTYPE html><html><head><meta http-equiv=\"Content-Security-Policy\" content=\"default-src "
                   "'none'\"></head><body><svg class=\"plot\" width=\"100\" height=\"50\"><rect width=\"10\" "
                   "height=\"10\"/></svg><img src=\"http://127.0.0.1:9/y.png\"></body></html>");
  c = check(d / "csp.html", d / "b.png", "");
  EXPECT_EQ(c.status, 1) << c.out;
  EXPECT_NE(c.out.find("FAIL:"), std::string::npos) << c.out;
  // A plot that lays out with zero size.
  test::write_text(d / "zero.html",
                   "<!DOCTYPE html><html><body><svg class=\"plot\" id=\"z\" width=\"0\" height=\"50\"><rect "
                   "width=\"10\" height=\"10\"/></svg></body></html>");
  c = check(d / "zero.html", d / "c.png", "");
  EXPECT_EQ(c.status, 1) << c.out;
  EXPECT_NE(c.out.find("FAIL: svg #z (plot) has size 0x50"), std::string::npos) << c.out;
}

}  // namespace
}  // namespace lrnav::report
