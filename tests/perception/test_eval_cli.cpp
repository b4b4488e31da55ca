// SPDX-License-Identifier: MIT
// lrnav eval and lrnav calibrate: contracts, and the minimal JSON reader they rely on.
#include <gtest/gtest.h>

#include <filesystem>

#include "cli_util.h"
#include "core/calibration.h"
#include "firmware/commands.h"
#include "firmware/json_mini.h"

namespace lrnav::test {
namespace {

namespace fs = std::filesystem;

TEST(JsonMini, ParsesTheMetaFilesAndRejectsMalformedText) {
  fw::JsonValue v;
  std::string err;
  ASSERT_TRUE(fw::parse_json(R"({"kind": "drive", "fps": 4.0, "hfov_deg": 56, "style": {"wall": [0.5, 1e-3],
                                 "ok": true, "x": null, "s": "a\"b\u00e9"}})", v, err)) << err;
  double x = 0;
  EXPECT_TRUE(v.number("fps", x));
  EXPECT_EQ(x, 4.0);
  EXPECT_EQ(v.get("kind")->str, "drive");
  EXPECT_EQ(v.get("style")->get("wall")->arr[1].num, 1e-3);
  EXPECT_EQ(v.get("style")->get("s")->str, "a\"b\xc3\xa9");
  EXPECT_FALSE(v.number("kind", x)) << "a string is not a number";
  for (const char* bad : {"", "{", "{\"a\" 1}", "{\"a\": 1,}", "[1 2]", "{\"a\": 01x}", "{\"a\": tru}",
                          "{\"a\": \"x}", "{} extra", "{\"a\": 1e999}", "{\"a\": -}", "{\"a\": \"\\q\"}"}) {
    EXPECT_FALSE(fw::parse_json(bad, v, err)) << bad;
    EXPECT_NE(err.find("offset"), std::string::npos) << bad;
  }
}

TEST(EvalCli, BadInputExitsWithStatus2) {
  const std::string d = scratch_dir();
  testing::internal::CaptureStderr();
  EXPECT_EQ(run(fw::cmd_eval, {}), 2);
  EXPECT_EQ(run(fw::cmd_eval, {d + "/missing"}), 2);
  std::ofstream(d + "/meta.json") << "{\"kind\": \"drive\", \"fps\": -1}";
  EXPECT_EQ(run(fw::cmd_eval, {d}), 2);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("meta.json"), std::string::npos) << err;
  EXPECT_NE(err.find("fps out of range"), std::string::npos) << err;
}

TEST(EvalCli, ScoresASetInTheLongFormat) {
  const std::string set = renders() + "/orient_03";
  if (!fs::exists(set)) GTEST_SKIP() << "render set not found at " << set;
  const std::string out = scratch_dir() + "/eval.csv";
  ASSERT_EQ(run(fw::cmd_eval, {set, "--csv", out}), 0);
  const auto rows = csv_rows(slurp(out));
  ASSERT_GT(rows.size(), 10u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"set", "group", "quantity", "metric", "value"}));
  bool mae = false;
  for (const auto& r : rows) {
    ASSERT_EQ(r.size(), 5u);
    if (r[0] == "orient_03" && r[2] == "heading_raw" && r[3] == "mae") {
      mae = true;
      EXPECT_LT(std::stod(r[4]), 3.0);
    }
  }
  EXPECT_TRUE(mae);
}

TEST(CalibrateCli, WritesACalibrationThatParsesAndFitsThePhaseMeasure) {
  const std::string a = renders() + "/orient_00", b = renders() + "/drive_00c";
  if (!fs::exists(a) || !fs::exists(b)) GTEST_SKIP() << "render set not found at " << renders();
  const std::string out = scratch_dir() + "/fit.cal";
  testing::internal::CaptureStderr();
  ASSERT_EQ(run(fw::cmd_calibrate, {a, b, "--out", out}), 0);
  const std::string table = testing::internal::GetCapturedStderr();
  EXPECT_NE(table.find("col_phase"), std::string::npos) << table;
  const std::string text = slurp(out);
  Calibration c;
  CalibrationError e;
  ASSERT_TRUE(parse_calibration(text.data(), text.size(), c, e).ok()) << e.line << ": " << e.what;
  EXPECT_NEAR(c[MeasureId::col_phase].gain, 1.0f, 0.25f);
  EXPECT_NEAR(c[MeasureId::col_phase].offset, 0.0f, 1.0f);
  EXPECT_LT(c[MeasureId::col_phase].variance, 10.0f);
  testing::internal::CaptureStderr();
  EXPECT_EQ(run(fw::cmd_calibrate, {a, "--fit", "everything"}), 2);
  EXPECT_EQ(run(fw::cmd_calibrate, {}), 2);
  testing::internal::GetCapturedStderr();
}

}  // namespace
}  // namespace lrnav::test
