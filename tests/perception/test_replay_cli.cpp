// SPDX-License-Identifier: MIT
// lrnav replay's contract (issue 2): options, CSV columns, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "cli_util.h"
#include "firmware/commands.h"

namespace lrnav::test {
namespace {

namespace fs = std::filesystem;
using fw::cmd_replay;

const char* kHeader =
    "frame,file,valid,gated,heading_deg,heading_raw_deg,col_entropy,col_symmetry,col_phase,col_vp,"
    "col_lights,distance_m,dist_ttc_m,dist_jeffrey_m,dist_entropy_m,proc_us";

void copy_frames(const std::string& from, const std::string& to, int n) {
  for (int k = 0; k < n; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04d.pgm", k);
    fs::copy_file(fs::path(from) / name, fs::path(to) / name);
  }
}

void expect_no_nan_or_inf(const std::string& csv) {
  for (const char* bad : {"nan", "NaN", "inf", "INF"}) EXPECT_EQ(csv.find(bad), std::string::npos) << bad;
}

TEST(ReplayCli, MissingOrEmptyFolderExitsWithStatus2) {
  const std::string d = scratch_dir();
  testing::internal::CaptureStderr();
  EXPECT_EQ(run(cmd_replay, {d + "/does-not-exist"}), 2);
  std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("does-not-exist"), std::string::npos) << err;
  testing::internal::CaptureStderr();
  EXPECT_EQ(run(cmd_replay, {d}), 2);
  err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("no image files"), std::string::npos) << err;
  testing::internal::CaptureStderr();
  EXPECT_EQ(run(cmd_replay, {}), 2);
  EXPECT_EQ(run(cmd_replay, {d, "--hfov", "abc"}), 2);
  EXPECT_EQ(run(cmd_replay, {d, "--fps", "0"}), 2);
  EXPECT_EQ(run(cmd_replay, {d, "--bogus"}), 2);
  testing::internal::GetCapturedStderr();
}

TEST(ReplayCli, BadFilesGiveOneStderrLineAndAnInvalidRow) {
  const std::string set = renders() + "/drive_00c";
  if (!fs::exists(set)) GTEST_SKIP() << "render set not found at " << set;
  const std::string d = scratch_dir();
  copy_frames(set, d, 6);
  {  // frame 2 truncated, frame 4 garbage
    const std::string good = slurp(d + "/frame_0002.pgm");
    std::ofstream(d + "/frame_0002.pgm", std::ios::binary | std::ios::trunc) << good.substr(0, good.size() / 3);
    std::ofstream(d + "/frame_0004.pgm", std::ios::binary | std::ios::trunc) << "hello";
  }
  const std::string out = d + "/out.csv";
  testing::internal::CaptureStderr();
  ASSERT_EQ(run(cmd_replay, {d, "--csv", out, "--no-gate"}), 0);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 2) << err;
  EXPECT_NE(err.find("frame_0002.pgm"), std::string::npos) << err;
  EXPECT_NE(err.find("truncated"), std::string::npos) << err;
  EXPECT_NE(err.find("frame_0004.pgm"), std::string::npos) << err;
  const std::string csv = slurp(out);
  expect_no_nan_or_inf(csv);
  const auto rows = csv_rows(csv);
  ASSERT_EQ(rows.size(), 7u);
  EXPECT_EQ(csv.substr(0, std::strlen(kHeader)), kHeader);
  for (size_t k = 1; k < rows.size(); ++k) {
    ASSERT_GE(rows[k].size(), 16u);
    EXPECT_EQ(rows[k][0], std::to_string(k - 1));
    const bool bad = k - 1 == 2 || k - 1 == 4;
    EXPECT_EQ(rows[k][2], bad ? "0" : "1") << k;
    if (bad) EXPECT_EQ(rows[k][4], "") << "no heading on a bad frame";
    else EXPECT_NE(rows[k][4], "");
  }
}

TEST(ReplayCli, SignConventionAndColumnsOnARenderedSweep) {
  const std::string set = renders() + "/orient_00";
  if (!fs::exists(set)) GTEST_SKIP() << "render set not found at " << set;
  const std::string d = scratch_dir();
  // Frame 0: yaw -20 (turned left, vanishing point right of centre); frame 40: yaw +20.
  fs::copy_file(set + "/frame_0000.pgm", d + "/a.pgm");
  fs::copy_file(set + "/frame_0040.pgm", d + "/b.pgm");
  const std::string out = d + "/out.csv";
  ASSERT_EQ(run(cmd_replay, {d, "--csv", out, "--no-gate", "--speed", "0"}), 0);
  const auto rows = csv_rows(slurp(out));
  ASSERT_EQ(rows.size(), 3u);
  const double raw_a = std::stod(rows[1][5]), raw_b = std::stod(rows[2][5]);
  EXPECT_LT(raw_a, -15.0);
  EXPECT_GT(raw_b, 15.0);
  const double phase_a = std::stod(rows[1][8]);
  EXPECT_GT(phase_a, 20.0) << "column in 32-pixel coordinates, right of the centre";
  EXPECT_LT(phase_a, 31.5);
  // A calibration file with a bad line is refused with its line number.
  const std::string cal = d + "/bad.cal";
  std::ofstream(cal) << "hfov_deg = 56\ncol_phase.gain = x\n";
  testing::internal::CaptureStderr();
  EXPECT_EQ(run(cmd_replay, {d, "--calib", cal}), 2);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("bad.cal:2:"), std::string::npos) << err;
}

}  // namespace
}  // namespace lrnav::test
