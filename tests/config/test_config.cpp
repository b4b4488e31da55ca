// SPDX-License-Identifier: MIT
// The TOML configuration: defaults, the example file, and each kind of error naming the
// key and its line (unknown key, unknown table, wrong type, out of range, bad enum value,
// bad port spec, bad list element, syntax error, cross-key clash, unreadable file).
#include <gtest/gtest.h>

#include <string>

#include "firmware/config.h"

namespace lrnav::fw {
namespace {

struct Loaded {
  bool ok = false;
  Config cfg;
  std::vector<ConfigError> errors;
};

Loaded load(const std::string& text) {
  Loaded l;
  l.ok = load_config_string(text, "test.toml", l.cfg, l.errors);
  return l;
}

void expect_one_error(const std::string& text, const std::string& key, int line, const std::string& fragment) {
  const Loaded l = load(text);
  EXPECT_FALSE(l.ok) << text;
  ASSERT_EQ(l.errors.size(), 1u) << text;
  EXPECT_EQ(l.errors[0].key, key) << text;
  EXPECT_EQ(l.errors[0].line, line) << text;
  EXPECT_NE(l.errors[0].message.find(fragment), std::string::npos) << l.errors[0].message;
  const std::string f = format_error("test.toml", l.errors[0]);
  EXPECT_NE(f.find("test.toml:" + std::to_string(line) + ": " + key + ": "), std::string::npos) << f;
}

TEST(Config, EmptyFileGivesDefaults) {
  const Loaded l = load("");
  ASSERT_TRUE(l.ok);
  EXPECT_EQ(l.cfg.base.port, "serial:/dev/ttyS0@9600");
  EXPECT_EQ(l.cfg.camera.formats, (std::vector<std::string>{"GREY", "YUYV", "MJPG"}));
  EXPECT_DOUBLE_EQ(l.cfg.safety.stop_distance_m, 0.35);
  EXPECT_DOUBLE_EQ(l.cfg.perception.gate_threshold, 0.01);
  EXPECT_EQ(l.cfg.scheduler.tick_hz, 30);
}

TEST(Config, ValuesAreRead) {
  const Loaded l = load(
      "log_level = \"debug\"\n"
      "[camera]\nformats = [\"MJPG\"]\nhfov_deg = 70\n"
      "[base]\nport = \"can:can0\"\nmax_speed_mps = 0.3\n"
      "[base.can]\nleft_node = 5\nright_node = 6\nleft_inverted = false\n"
      "[base.p3at]\ndistance_unit_mm = 0.465\nhost_baud = 115200\n");
  ASSERT_TRUE(l.ok) << (l.errors.empty() ? "" : l.errors[0].message);
  EXPECT_EQ(l.cfg.log_level, "debug");
  EXPECT_EQ(l.cfg.camera.formats, std::vector<std::string>{"MJPG"});
  EXPECT_DOUBLE_EQ(l.cfg.camera.hfov_deg, 70.0);  // an integer is accepted for a number
  EXPECT_EQ(l.cfg.base.port, "can:can0");
  EXPECT_EQ(l.cfg.base.can.left_node, 5);
  EXPECT_FALSE(l.cfg.base.can.left_inverted);
  EXPECT_DOUBLE_EQ(l.cfg.base.p3at.distance_unit_mm, 0.465);
  EXPECT_EQ(l.cfg.base.p3at.host_baud, 115200);
}

TEST(Config, TheExampleFileIsValid) {
  Config c;
  std::vector<ConfigError> e;
  ASSERT_TRUE(load_config_file(std::string(LRNAV_SOURCE_DIR) + "/firmware/lrnav.toml", c, e))
      << (e.empty() ? "" : format_error("lrnav.toml", e[0]));
  EXPECT_EQ(c.base.p3at.host_baud, 38400);
}

TEST(Config, UnknownKey) { expect_one_error("[base]\nport = \"tcp:a:1\"\nspeed = 1\n", "base.speed", 3, "unknown key"); }
TEST(Config, UnknownTable) { expect_one_error("\n[motors]\nx = 1\n", "motors", 2, "unknown table"); }
TEST(Config, UnknownTopLevelKey) { expect_one_error("verbose = true\n", "verbose", 1, "unknown key"); }
TEST(Config, WrongType) {
  expect_one_error("[base]\nmax_speed_mps = \"fast\"\n", "base.max_speed_mps", 2, "expected a number, got a string");
  expect_one_error("[base.can]\nleft_node = 1.5\n", "base.can.left_node", 2, "expected an integer, got a float");
  expect_one_error("[base.p3at]\nrequest_config = 1\n", "base.p3at.request_config", 2, "expected a boolean");
  expect_one_error("base = 3\n", "base", 1, "expected a table");
}
TEST(Config, OutOfRange) {
  expect_one_error("[base]\n\nmax_speed_mps = 2.5\n", "base.max_speed_mps", 3, "out of range [0.0, 1.5]");
  expect_one_error("[base.can]\nright_node = 128\n", "base.can.right_node", 2, "128 is out of range [1, 127]");
  expect_one_error("[safety]\nstop_distance_m = -1\n", "safety.stop_distance_m", 2, "out of range");
  expect_one_error("[camera]\nhfov_deg = nan\n", "camera.hfov_deg", 2, "finite");
}
TEST(Config, BadEnumsPortsAndLists) {
  expect_one_error("log_level = \"chatty\"\n", "log_level", 1, "'chatty' is not one of");
  expect_one_error("[base]\nport = \"serial:/dev/ttyS0@1200\"\n", "base.port", 2, "baud '1200'");
  expect_one_error("[base]\nport = \"ttyS0\"\n", "base.port", 2, "unknown kind");
  expect_one_error("[camera]\nformats = [\"GREY\", \"H264\"]\n", "camera.formats", 2, "'H264'");
  expect_one_error("[camera]\nformats = []\n", "camera.formats", 2, "empty");
  expect_one_error("[camera]\nformats = [\"GREY\", \"GREY\"]\n", "camera.formats", 2, "twice");
  expect_one_error("[base.p3at]\nhost_baud = 1000\n", "base.p3at.host_baud", 2, "1000 is not 0 or one of");
}
TEST(Config, SyntaxErrorHasItsLine) {
  const Loaded l = load("[base]\nport = \"tcp:a:1\"\nmax_speed_mps = = 3\n");
  ASSERT_FALSE(l.ok);
  ASSERT_EQ(l.errors.size(), 1u);
  EXPECT_EQ(l.errors[0].line, 3);
  EXPECT_TRUE(l.errors[0].key.empty());
}
TEST(Config, NodeClashNamesTheKeyInTheFile) {
  expect_one_error("[base.can]\n\nleft_node = 2\n", "base.can.left_node", 3, "same node id 2");
}
TEST(Config, MissingCalibrationFile) {
  expect_one_error("[perception]\ncalibration_file = \"/nonexistent/calib.toml\"\n", "perception.calibration_file", 2,
                   "cannot read");
}
TEST(Config, AllErrorsReportedInFileOrderAndNothingApplied) {
  Config c;
  c.base.port = "sentinel";
  std::vector<ConfigError> e;
  ASSERT_FALSE(load_config_string("[base]\nport = \"tcp:h:1\"\nmax_speed_mps = 9\n[camera]\nfps = 0\n", "t", c, e));
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0].line, 3);
  EXPECT_EQ(e[1].line, 5);
  EXPECT_EQ(c.base.port, "sentinel") << "an invalid configuration must not be applied";
}
TEST(Config, UnreadableFile) {
  Config c;
  std::vector<ConfigError> e;
  EXPECT_FALSE(load_config_file("/nonexistent/lrnav.toml", c, e));
  ASSERT_EQ(e.size(), 1u);
  EXPECT_NE(e[0].message.find("cannot open"), std::string::npos);
}
TEST(Config, DumpListsEveryKeyAndReloads) {
  Config c;
  c.base.port = "tcp:robot:8101";
  c.camera.formats = {"YUYV"};
  const std::string d = dump_effective(c);
  EXPECT_NE(d.find("base.port = \"tcp:robot:8101\"\n"), std::string::npos);
  EXPECT_NE(d.find("camera.formats = [\"YUYV\"]\n"), std::string::npos);
  // Dotted keys are valid TOML: the dump reads back to the same values.
  const Loaded l = load(d);
  ASSERT_TRUE(l.ok) << (l.errors.empty() ? "" : l.errors[0].key + ": " + l.errors[0].message);
  EXPECT_EQ(l.cfg.base.port, "tcp:robot:8101");
  EXPECT_EQ(dump_effective(l.cfg), d);
}

// Keys added for lrnav run.
TEST(Config, LogSectionDefaultsAndRanges) {
  const Loaded d = load("");
  ASSERT_TRUE(d.ok);
  EXPECT_EQ(d.cfg.log.flight_recorder, "/var/lib/lrnav/flight.bin");
  EXPECT_EQ(d.cfg.log.flight_recorder_slots, 16384);
  EXPECT_EQ(d.cfg.log.status_interval_s, 5);
  const Loaded l = load("[log]\nflight_recorder = \"\"\nflight_recorder_slots = 64\nstatus_interval_s = 1\n");
  ASSERT_TRUE(l.ok);
  EXPECT_TRUE(l.cfg.log.flight_recorder.empty());
  expect_one_error("[log]\nflight_recorder_slots = 10\n", "log.flight_recorder_slots", 2, "out of range");
  expect_one_error("[log]\nstatus_interval_s = 0\n", "log.status_interval_s", 2, "out of range");
}

TEST(Config, ReplayCameraNeedsAReadableFolder) {
  expect_one_error("[camera]\ndevice = \"replay:\"\n", "camera.device", 2, "needs a folder");
  expect_one_error("[camera]\ndevice = \"replay:/nonexistent/frames\"\n", "camera.device", 2,
                   "cannot read the replay folder '/nonexistent/frames'");
  const Loaded l = load("[camera]\ndevice = \"replay:/tmp\"\n");
  EXPECT_TRUE(l.ok);
}

TEST(Config, TaskBudgetsMustFitInATick) {
  // 200 Hz: 5000 us per tick; camera 2000 + perception 5000 + filter 500 do not fit.
  expect_one_error("[scheduler]\ntick_hz = 200\nbudget_perception_us = 5000\n", "scheduler.budget_perception_us", 3,
                   "does not fit in one tick at tick_hz 200 (5000 us)");
  expect_one_error("[scheduler]\nbudget_base_us = 40000\n", "scheduler.budget_base_us", 2, "does not fit");
}

TEST(Config, ResolvesPathsFromTheConfigurationFolder) {
  EXPECT_EQ(resolve_config_path("/etc/lrnav/lrnav.toml", "cal/a.cal"), "/etc/lrnav/cal/a.cal");
  EXPECT_EQ(resolve_config_path("/etc/lrnav/lrnav.toml", "/abs/a.cal"), "/abs/a.cal");
  EXPECT_EQ(resolve_config_path("lrnav.toml", "frames"), "./frames");
  EXPECT_EQ(resolve_config_path("lrnav.toml", ""), "");
}

// The explorer's memory keys (docs/configuration.md, [explorer]; run_setup.cpp hands them to the
// controller's ExplorerConfig) load with their defaults; out-of-range values are named.
TEST(Config, ExplorerMemoryKeys) {
  const Loaded d = load("");
  EXPECT_TRUE(d.cfg.explorer.branch_memory);
  EXPECT_DOUBLE_EQ(d.cfg.explorer.branch_match_radius_m, 2.0);
  EXPECT_DOUBLE_EQ(d.cfg.explorer.side_memory_radius_m, 1.5);
  const Loaded l = load("[explorer]\nbranch_memory = false\nbranch_match_radius_m = 3.5\nside_memory_radius_m = 0.5\n");
  ASSERT_TRUE(l.ok);
  EXPECT_FALSE(l.cfg.explorer.branch_memory);
  EXPECT_DOUBLE_EQ(l.cfg.explorer.branch_match_radius_m, 3.5);
  EXPECT_DOUBLE_EQ(l.cfg.explorer.side_memory_radius_m, 0.5);
  expect_one_error("[explorer]\nbranch_match_radius_m = 0.1\n", "explorer.branch_match_radius_m", 2, "0.2");
  expect_one_error("[explorer]\nside_memory_radius_m = 6\n", "explorer.side_memory_radius_m", 2, "5");
  expect_one_error("[explorer]\nbranch_memory = 1\n", "explorer.branch_memory", 2, "expected a boolean");
}

// The wall guard's and keeping right's keys: defaults, values, named range errors.
TEST(Config, ExplorerGuardAndKeepRightKeys) {
  const Loaded d = load("");
  EXPECT_DOUBLE_EQ(d.cfg.explorer.sonar_guard_m, 0.5);
  EXPECT_DOUBLE_EQ(d.cfg.explorer.sonar_guard_axis_deg, 12.0);
  EXPECT_DOUBLE_EQ(d.cfg.explorer.keep_right_wall_m, 1.0);
  EXPECT_DOUBLE_EQ(d.cfg.explorer.keep_right_min_width_m, 2.7);
  const Loaded l = load("[explorer]\nsonar_guard_m = 0\nsonar_guard_axis_deg = 20\nkeep_right_wall_m = 0.8\n"
                        "keep_right_min_width_m = 3.2\n");
  ASSERT_TRUE(l.ok);
  EXPECT_DOUBLE_EQ(l.cfg.explorer.sonar_guard_m, 0.0);
  EXPECT_DOUBLE_EQ(l.cfg.explorer.sonar_guard_axis_deg, 20.0);
  EXPECT_DOUBLE_EQ(l.cfg.explorer.keep_right_wall_m, 0.8);
  EXPECT_DOUBLE_EQ(l.cfg.explorer.keep_right_min_width_m, 3.2);
  expect_one_error("[explorer]\nsonar_guard_m = 2.5\n", "explorer.sonar_guard_m", 2, "2");
  expect_one_error("[explorer]\nsonar_guard_axis_deg = -1\n", "explorer.sonar_guard_axis_deg", 2, "45");
  expect_one_error("[explorer]\nkeep_right_wall_m = 4\n", "explorer.keep_right_wall_m", 2, "3");
}
}  // namespace
}  // namespace lrnav::fw
