// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <unistd.h>

#include "firmware/report/csv.h"
#include "firmware/report/logs.h"

namespace lrnav::report {
namespace {

bool has_note(const Notes& n, long line, const std::string& part) {
  for (const Note& x : n.all())
    if ((line < 0 || x.line == line) && x.what.find(part) != std::string::npos) return true;
  return false;
}

std::string all_notes(const Notes& n) {
  std::string s;
  for (const Note& x : n.all()) s += x.file + ":" + std::to_string(x.line) + ": " + x.what + "\n";
  return s;
}

TEST(ReportCsv, SplitsCellsWithQuotesAndEmptyCells) {
  const auto c = split_csv_line("a,,\"b,c\",\"say \"\"hi\"\"\",");
  ASSERT_EQ(c.size(), 5u);
  EXPECT_EQ(c[0], "a");
  EXPECT_EQ(c[1], "");
  EXPECT_EQ(c[2], "b,c");
  EXPECT_EQ(c[3], "say \"hi\"");
  EXPECT_EQ(c[4], "");
}

TEST(ReportCsv, NumbersMustBeWholeAndFinite) {
  double v = 0;
  EXPECT_TRUE(parse_number("1.5", v));
  EXPECT_DOUBLE_EQ(v, 1.5);
  EXPECT_TRUE(parse_number(" -2e3 ", v));
  EXPECT_DOUBLE_EQ(v, -2000);
  EXPECT_FALSE(parse_number("", v));
  EXPECT_FALSE(parse_number("1.5x", v));
  EXPECT_FALSE(parse_number("nan", v));
  EXPECT_FALSE(parse_number("inf", v));
  EXPECT_FALSE(parse_number("1e999", v));
}

TEST(ReportCsv, HeaderLinesAreNamesNotNumbers) {
  EXPECT_TRUE(is_header_line({"frame", "file", "heading_deg"}));
  EXPECT_FALSE(is_header_line({"0", "frame_0000.pgm", "1.5"}));
  EXPECT_FALSE(is_header_line({"frame"}));
  EXPECT_FALSE(is_header_line({"", "a"}));
  EXPECT_FALSE(is_header_line({"this is not a row"}));
}

TEST(ReportCsv, ReadsColumnsByNameAndToleratesCrLfAndExtraColumns) {
  Notes n;
  const auto t = parse_csv("b,a,extra\r\n1,2,x\r\n3,,y\r\n", "t.csv", n);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_TRUE(n.empty()) << all_notes(n);
  EXPECT_EQ(t[0].col("a"), 1);
  EXPECT_EQ(t[0].col("missing"), -1);
  const auto a = numeric_column(t[0], "a", "t.csv", n);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_DOUBLE_EQ(a[0], 2);
  EXPECT_TRUE(std::isnan(a[1]));  // empty cell = invalid measure
  const auto missing = numeric_column(t[0], "missing", "t.csv", n);
  EXPECT_TRUE(std::isnan(missing[0]));
  EXPECT_EQ(t[0].row_line[1], 3);
}

TEST(ReportCsv, TruncatedLastRowIsSkippedWithItsLine) {
  Notes n;
  const auto t = parse_csv("a,b,c\n1,2,3\n4,5", "cut.csv", n);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].size(), 1u);
  EXPECT_TRUE(has_note(n, 3, "truncated")) << all_notes(n);
}

TEST(ReportCsv, ANewHeaderStartsANewTable) {
  Notes n;
  const auto t = parse_csv("frame,heading_deg\n0,1\n1,2\nt_s,x_m,z_m,state\n0,0,0,follow\n", "mixed.csv", n);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].size(), 2u);
  EXPECT_EQ(t[1].size(), 1u);
  EXPECT_EQ(t[1].header_line, 4);
  EXPECT_TRUE(has_note(n, 4, "new header")) << all_notes(n);
}

TEST(ReportCsv, BadNumbersAndBinaryAreNotedByLine) {
  Notes n;
  const std::string text = std::string("a,b\n1,2\n1,zz\n") + std::string("\0\1,\2", 4) + "\n";
  const auto t = parse_csv(text, "bin.csv", n);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_TRUE(has_note(n, 4, "binary")) << all_notes(n);
  const auto b = numeric_column(t[0], "b", "bin.csv", n);
  EXPECT_TRUE(std::isnan(b[1]));
  EXPECT_TRUE(has_note(n, 3, "'zz' is not a finite number")) << all_notes(n);
}

TEST(ReportLogs, ClassifiesEachLogKindByItsHeader) {
  EXPECT_EQ(classify_header({"frame", "file", "valid", "gated", "heading_deg", "extra"}), LogKind::replay);
  EXPECT_EQ(classify_header({"t_s", "x_m", "z_m", "yaw_deg", "v_mps", "w_dps", "state"}), LogKind::sim);
  EXPECT_EQ(classify_header({"seq", "t_s", "kind", "state"}), LogKind::flight);
  EXPECT_EQ(classify_header({"frame", "x_m", "z_m", "yaw_deg", "dist_to_end_m"}), LogKind::truth);
  EXPECT_EQ(classify_header({"frame", "file", "col_entropy", "proc_us"}), LogKind::replay);  // no heading column
  EXPECT_EQ(classify_header({"a", "b"}), LogKind::unknown);
}

TEST(ReportLogs, LoadsTheFixturesOfEveryKind) {
  Notes n;
  Inputs in;
  const std::string d = LRNAV_REPORT_DATA;
  EXPECT_TRUE(load_log(d + "/replay.csv", in, n));
  EXPECT_TRUE(load_log(d + "/sim.csv", in, n));
  EXPECT_TRUE(load_log(d + "/flight.csv", in, n));
  EXPECT_TRUE(load_log(d + "/summary.json", in, n));
  EXPECT_TRUE(load_log(d + "/world_l.toml", in, n));
  EXPECT_TRUE(load_log(d + "/truth.csv", in, n));
  EXPECT_TRUE(n.empty()) << all_notes(n);
  ASSERT_EQ(in.replays.size(), 1u);
  EXPECT_EQ(in.replays[0].c.n, 60u);
  EXPECT_TRUE(std::isnan(in.replays[0].c.at("col_entropy", 4)));  // gated frame: measures empty
  ASSERT_EQ(in.sims.size(), 1u);
  EXPECT_EQ(in.sims[0].c.str("state", 0), "startup");
  ASSERT_EQ(in.flights.size(), 1u);
  EXPECT_EQ(in.flights[0].ticks.n, 200u);
  EXPECT_GT(in.flights[0].tasks.n, 0u);
  EXPECT_GT(in.flights[0].events.n, 0u);
  ASSERT_EQ(in.worlds.size(), 1u);
  EXPECT_EQ(in.worlds[0].corridors.size(), 2u);
  EXPECT_EQ(in.truths.size(), 1u);
  EXPECT_EQ(in.summaries.size(), 1u);
}

TEST(ReportLogs, MixedLogKeepsBothPartsAndNamesTheBadLines) {
  Notes n;
  Inputs in;
  EXPECT_TRUE(load_log(std::string(LRNAV_REPORT_DATA) + "/bad_mixed.csv", in, n));
  ASSERT_EQ(in.replays.size(), 1u);
  ASSERT_EQ(in.sims.size(), 1u);
  EXPECT_EQ(in.replays[0].c.n, 19u);
  EXPECT_EQ(in.sims[0].c.n, 119u);
  EXPECT_TRUE(has_note(n, 13, "'abc' is not a finite number")) << all_notes(n);
  EXPECT_TRUE(has_note(n, 14, "1 cell where the header (line 1) has 25; row skipped")) << all_notes(n);
  EXPECT_TRUE(has_note(n, 22, "new header")) << all_notes(n);
}

TEST(ReportLogs, UnreadableAndUnknownFilesGiveNotesNotCrashes) {
  Notes n;
  Inputs in;
  EXPECT_FALSE(load_log("/nonexistent/log.csv", in, n));
  EXPECT_TRUE(has_note(n, 0, "cannot open")) << all_notes(n);
  EXPECT_FALSE(load_log(std::string(LRNAV_REPORT_DATA) + "/bad_world.toml", in, n));
  EXPECT_TRUE(has_note(n, 5, "world file")) << all_notes(n);
  EXPECT_FALSE(load_log(LRNAV_REPORT_DATA, in, n));
  EXPECT_TRUE(has_note(n, 0, "directory")) << all_notes(n);
}

// Whatever the bytes, loading gives logs or notes, never a crash (run under the sanitizer
// presets too).
TEST(ReportLogs, RandomAndTruncatedInputNeverCrashes) {
  const std::string path = "/tmp/lrnav-report-fuzz-" + std::to_string(::getpid());
  std::mt19937 rng(9);
  const std::string replay_head = "frame,file,valid,gated,heading_deg,col_entropy\n0,a.pgm,1,0,1.5,15\n";
  const std::string seeds[] = {replay_head, "LRNAVFR1", "{\"cpu\": [", "[[corridor]]\nx0 = ", "seq,t_s,kind\n1,0,tick\n",
                               std::string(70000, 'x') + "\n1,2\n"};
  for (int round = 0; round < 300; ++round) {
    std::string bytes = seeds[static_cast<size_t>(round) % (sizeof seeds / sizeof seeds[0])];
    const size_t extra = rng() % 400;
    for (size_t i = 0; i < extra; ++i) {
      const auto r = static_cast<uint32_t>(rng());
      bytes.push_back(r % 3 == 0 ? ",\n0123456789.-e\"{}[]:"[r % 22] : static_cast<char>(r & 0xFF));
    }
    std::FILE* f = std::fopen(path.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    std::fwrite(bytes.data(), 1, bytes.size(), f);
    std::fclose(f);
    Notes n;
    Inputs in;
    const bool ok = load_log(path, in, n);
    if (!ok) {
      EXPECT_FALSE(n.empty()) << "round " << round << ": nothing read and no note";
    }
    for (const ReplayLog& r : in.replays)
      for (const auto& [k, v] : r.c.num)
        for (double x : v) EXPECT_FALSE(std::isinf(x)) << k;
  }
  std::remove(path.c_str());
}

}  // namespace
}  // namespace lrnav::report
