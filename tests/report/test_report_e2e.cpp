// SPDX-License-Identifier: MIT
// lrnav report run as a program on the fixtures in data/: every log kind, frames and truth
// found the documented ways, and damaged input giving a page with notes (or exit 2 when
// nothing at all can be read).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "drivers/os/flight_recorder.h"
#include "report_test_util.h"

namespace lrnav::report {
namespace {

using test::count;
using test::read_text;
using test::TempDir;

const std::string kData = LRNAV_REPORT_DATA;

// The page must be self-contained: no script, no external reference of any kind.
void expect_self_contained(const std::string& html) {
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("src="), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("url("), std::string::npos);
  EXPECT_EQ(html.find("href=\"http"), std::string::npos);
  for (size_t p = html.find("<a href=\""); p != std::string::npos; p = html.find("<a href=\"", p + 1))
    EXPECT_EQ(html[p + 9], '#') << "only links inside the page";
  EXPECT_EQ(count(html, "http://") + count(html, "https://"), count(html, "xmlns=\"http://www.w3.org/2000/svg\""));
  EXPECT_NE(html.find("Content-Security-Policy\" content=\"default-src 'none'"), std::string::npos);
  EXPECT_EQ(html.find(">nan<"), std::string::npos);
}

TEST(ReportCommand, ReplayWithFramesAndTruthFromTheFrameFolder) {
  TempDir d("e2e-replay");
  test::write_corridor_frames(d.path(), 60);
  test::write_text(d / "truth.csv", read_text(kData + "/truth.csv"));
  const std::string out = d / "r.html";
  const test::RunResult r = test::lrnav("report " + kData + "/replay.csv --frames " + d.path() + " -o " + out);
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string html = read_text(out);
  expect_self_contained(html);
  EXPECT_NE(html.find("id=\"replay0-heading\""), std::string::npos);
  EXPECT_NE(html.find("id=\"replay0-distance\""), std::string::npos);
  EXPECT_NE(html.find("id=\"replay0-gate\""), std::string::npos);
  EXPECT_NE(html.find("id=\"replay0-cpu\""), std::string::npos);
  EXPECT_NE(html.find("id=\"replay0-geometry\""), std::string::npos);
  // Gate decisions counted from the fixture: every 5th frame gated, frame 37 invalid.
  EXPECT_NE(html.find("Gate decisions: 47 processed, 12 gated, 1 invalid"), std::string::npos);
  EXPECT_NE(html.find("Heading against truth"), std::string::npos);
  EXPECT_NE(html.find("sign right, |yaw| ≥ 5°"), std::string::npos);
  EXPECT_NE(html.find("median relative error"), std::string::npos);
  EXPECT_EQ(count(html, "<svg class=\"frame\""), 6u);
  EXPECT_EQ(count(html, "href=\"data:image/png;base64,iVBORw0KGgo"), 6u);
  EXPECT_NE(html.find("three-line model"), std::string::npos);
  EXPECT_NE(html.find("left wall-floor boundary"), std::string::npos);
  EXPECT_EQ(html.find("id=\"notes\""), std::string::npos) << "clean input, no notes expected";
}

TEST(ReportCommand, ChosenMomentsAndTruthGivenExplicitly) {
  TempDir d("e2e-moments");
  test::write_corridor_frames(d.path(), 60);
  const std::string out = d / "r.html";
  const test::RunResult r = test::lrnav("report " + kData + "/replay.csv --frames " + d.path() + " --truth " + kData +
                                        "/truth.csv --moments 3,10,59 --hfov 56 -o " + out);
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string html = read_text(out);
  EXPECT_EQ(count(html, "<svg class=\"frame\""), 3u);
  EXPECT_NE(html.find("frame 59 · gated (measures skipped)"), std::string::npos);
  EXPECT_NE(html.find("Heading against truth"), std::string::npos);
}

TEST(ReportCommand, SimWithWorldAndSummaryAndFlightCsv) {
  TempDir d("e2e-sim");
  const std::string out = d / "s.html";
  const test::RunResult r = test::lrnav("report " + kData + "/sim.csv " + kData + "/flight.csv --world " + kData +
                                        "/world_l.toml --summary " + kData + "/summary.json -o " + out);
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string html = read_text(out);
  expect_self_contained(html);
  EXPECT_NE(html.find("id=\"sim0-map\""), std::string::npos);
  EXPECT_EQ(count(html, "fill=\"#f4f1e8\""), 2u);  // the two corridors of the world
  EXPECT_NE(html.find("collision at t="), std::string::npos);
  EXPECT_NE(html.find("collision: bumper"), std::string::npos);
  EXPECT_NE(html.find("right side open: entropy 5.1 &gt; 3.9"), std::string::npos);
  EXPECT_NE(html.find("id=\"sim0-states\""), std::string::npos);
  EXPECT_NE(html.find("id=\"flight0-states\""), std::string::npos);
  EXPECT_NE(html.find("event 3/2: stop: end of corridor"), std::string::npos);
  EXPECT_NE(html.find("id=\"cpu-flight0\""), std::string::npos);
  EXPECT_NE(html.find("id=\"cpu-summary0\""), std::string::npos);
  EXPECT_NE(html.find("perception mean 24.8 µs"), std::string::npos);
  EXPECT_NE(html.find("Gate decisions: 150 processed, 50 gated, 0 invalid"), std::string::npos);
}

TEST(ReportCommand, BinaryFlightRecorderFile) {
  TempDir d("e2e-flight");
  const std::string rec = d / "fr.bin";
  {
    os::FlightRecorder fr;
    ASSERT_TRUE(fr.open(rec.c_str(), 64, 0).ok());
    for (int i = 0; i < 40; ++i) {
      FlightRecord r;
      r.kind = FlightKind::tick;
      r.t_us = i * 33333;
      r.state = i < 20 ? 1 : 2;
      r.flags = kFlightFrameValid | kFlightHeadingValid | kFlightDistanceValid | (i % 3 == 0 ? kFlightGated : 0);
      r.tick.heading_deg = static_cast<float>(i % 7) - 3.0f;
      r.tick.distance_m = 5.0f - 0.1f * static_cast<float>(i);
      ASSERT_TRUE(fr.append(r).ok());
      if (i == 19) {
        FlightRecord e;
        e.kind = FlightKind::event;
        e.t_us = i * 33333 + 1000;
        e.state = 1;
        e.event.code = 7;
        std::snprintf(e.event.text, sizeof e.event.text, "end of corridor");
        ASSERT_TRUE(fr.append(e).ok());
      }
    }
    FlightRecord t;
    t.kind = FlightKind::task_stats;
    t.t_us = 1333320;
    std::snprintf(t.task.name, sizeof t.task.name, "perception");
    t.task.count = 40;
    t.task.mean_us = 22.5f;
    t.task.max_us = 70.0f;
    ASSERT_TRUE(fr.append(t).ok());
  }
  const std::string out = d / "f.html";
  const test::RunResult r = test::lrnav("report " + rec + " -o " + out);
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string html = read_text(out);
  expect_self_contained(html);
  EXPECT_NE(html.find("binary recorder file, 64 slots, 42 intact records"), std::string::npos);
  EXPECT_NE(html.find("<td>state 1</td><td>state 2</td><td>event 7/0: end of corridor</td>"), std::string::npos)
      << "transition with its reason";
  EXPECT_NE(html.find("event 7/0: end of corridor"), std::string::npos);
  EXPECT_NE(html.find("perception mean 22.5 µs"), std::string::npos);
  EXPECT_NE(html.find("Gate decisions: 26 processed, 14 gated, 0 invalid"), std::string::npos);
}

TEST(ReportCommand, TruncatedAndMixedLogsStillGiveAPageWithNotes) {
  TempDir d("e2e-bad");
  test::write_corridor_frames(d.path(), 3);
  test::write_text(d / "frame_0001.pgm", "P5\n160 120\n255\nshort");  // a corrupt frame
  const std::string out = d / "b.html";
  const test::RunResult r = test::lrnav("report " + kData + "/bad_truncated_replay.csv " + kData + "/bad_mixed.csv " +
                                        kData + "/bad_world.toml /nonexistent.csv --frames " + d.path() +
                                        " --moments 0,1,2 -o " + out);
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string html = read_text(out);
  expect_self_contained(html);
  ASSERT_NE(html.find("id=\"notes\""), std::string::npos);
  EXPECT_NE(html.find("bad_truncated_replay.csv:41: 2 cells where the header (line 1) has 25: truncated last row"),
            std::string::npos)
      << html.substr(html.find("id=\"notes\""), 3000);
  EXPECT_NE(html.find("bad_mixed.csv:13: column &#39;heading_deg&#39;: &#39;abc&#39; is not a finite number"),
            std::string::npos);
  EXPECT_NE(html.find("bad_mixed.csv:22: a new header starts here"), std::string::npos);
  EXPECT_NE(html.find("bad_world.toml:5: world file"), std::string::npos);
  EXPECT_NE(html.find("/nonexistent.csv: cannot open: No such file or directory"), std::string::npos);
  EXPECT_NE(html.find("frame_0001.pgm: frame for the strip: PGM truncated"), std::string::npos);
  // What could be read is still drawn: both replay parts, the sim part.
  EXPECT_NE(html.find("id=\"replay0-heading\""), std::string::npos);
  EXPECT_NE(html.find("id=\"replay1-heading\""), std::string::npos);
  EXPECT_NE(html.find("id=\"sim0-map\""), std::string::npos);
  // The same notes on stderr.
  EXPECT_NE(r.out.find("note: " + kData + "/bad_mixed.csv:14:"), std::string::npos) << r.out;
}

TEST(ReportCommand, FramesAndTruthBesideTheLogAreFound) {
  TempDir d("e2e-beside");
  test::write_corridor_frames(d.path(), 60);
  test::write_text(d / "truth.csv", read_text(kData + "/truth.csv"));
  test::write_text(d / "replay.csv", read_text(kData + "/replay.csv"));
  const std::string out = d / "r.html";
  const test::RunResult r = test::lrnav("report " + (d / "replay.csv") + " -o " + out);
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string html = read_text(out);
  EXPECT_NE(html.find("frames from " + d.path()), std::string::npos);
  EXPECT_NE(html.find("truth from " + (d / "truth.csv")), std::string::npos);
  EXPECT_EQ(count(html, "<svg class=\"frame\""), 6u);
}

TEST(ReportCommand, NothingReadableExitsTwoWithoutAPage) {
  TempDir d("e2e-none");
  test::write_text(d / "junk.csv", "hello,world\n1,2\n");
  const std::string out = d / "none.html";
  test::RunResult r = test::lrnav("report /nonexistent.csv " + (d / "junk.csv") + " -o " + out);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("/nonexistent.csv: cannot open"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("is not a replay, sim, flight-recorder or truth log"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("nothing could be read"), std::string::npos);
  EXPECT_FALSE(std::fopen(out.c_str(), "r"));
  r = test::lrnav("report " + kData + "/replay.csv");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("-o FILE is required"), std::string::npos) << r.out;
  r = test::lrnav("report " + kData + "/replay.csv --moments 1,x -o " + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("--moments"), std::string::npos) << r.out;
  r = test::lrnav("report " + kData + "/replay.csv -o /nonexistent-dir/x.html");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("cannot write /nonexistent-dir/x.html"), std::string::npos) << r.out;
}

TEST(ReportCommand, SharedRenderSetWhenPresent) {
  const std::string dir = std::string(LRNAV_SHARED_DIR) + "/datasets/corridor-renders/drive_01c";
  if (test::run("test -f " + dir + "/truth.csv").status != 0) GTEST_SKIP() << "no shared render set at " << dir;
  TempDir d("e2e-shared");
  // A replay log whose file column holds paths: frames and truth are found from it.
  const test::RunResult g = test::run("python3 " + kData + "/make_fixtures.py --truth " + dir + "/truth.csv --out " +
                                      d.path());
  if (g.status != 0) GTEST_SKIP() << "python3 could not make the log: " << g.out;
  const std::string out = d / "shared.html";
  const test::RunResult r = test::lrnav("report " + (d / "replay_from_truth.csv") + " -o " + out);
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string html = read_text(out);
  EXPECT_NE(html.find("frames from " + dir), std::string::npos);
  EXPECT_NE(html.find("truth from " + dir + "/truth.csv"), std::string::npos);
  EXPECT_EQ(count(html, "<svg class=\"frame\""), 6u);  // JPEG frames decoded
  EXPECT_EQ(html.find("id=\"notes\""), std::string::npos);
}

}  // namespace
}  // namespace lrnav::report
