// SPDX-License-Identifier: MIT
// lrnav junction: bad input is named and refused with exit status 2.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "firmware/commands.h"

namespace lrnav {
namespace {

int run(std::vector<std::string> args) {
  args.insert(args.begin(), {"lrnav", "junction"});
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  return fw::cmd_junction(static_cast<int>(argv.size()), argv.data());
}

std::string temp_dir(const char* name) {
  const std::string d = std::string(LRNAV_BINARY_DIR) + "/junction_cli_" + name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// Plain grey, or textured with the given amplitude.
void write_pgm(const std::string& path, int w, int h, int amp) {
  std::ofstream f(path, std::ios::binary);
  f << "P5\n" << w << " " << h << "\n255\n";
  for (uint32_t i = 0; i < static_cast<uint32_t>(w * h); ++i) {
    f.put(static_cast<char>(120 + amp * static_cast<int>(((i * 2654435761u) >> 13) % 5u)));
  }
}

TEST(JunctionCli, RefusesBadInput) {
  EXPECT_EQ(run({}), 2);                                     // no folder
  EXPECT_EQ(run({"/nonexistent/folder", "--step-deg", "3"}), 2);
  const std::string empty = temp_dir("empty");
  EXPECT_EQ(run({empty, "--step-deg", "3"}), 2);             // no frames
  const std::string few = temp_dir("few");
  for (int k = 0; k < 6; ++k) write_pgm(few + "/frame_000" + std::to_string(k) + ".pgm", 160, 120, k);
  EXPECT_EQ(run({few, "--step-deg", "60"}), 2);              // flat: every frame alike
  EXPECT_EQ(run({few, "--step-deg", "60"}), 2);              // too few frames
  EXPECT_EQ(run({few, "--step-deg", "3"}), 2);               // not a full turn
  EXPECT_EQ(run({few}), 2);                                  // --step-deg missing
  const std::string bad = temp_dir("bad");
  for (int k = 0; k < 12; ++k) write_pgm(bad + "/frame_00" + (k < 10 ? "0" : "") + std::to_string(k) + ".pgm", 160, 120, k);
  std::ofstream(bad + "/frame_0005.pgm", std::ios::trunc) << "P5\n160 120\n255\nshort";
  EXPECT_EQ(run({bad, "--step-deg", "30"}), 2);              // unreadable frame
  EXPECT_EQ(run({"--panorama", "/nonexistent.pgm"}), 2);
  EXPECT_EQ(run({"--panorama", few + "/frame_0000.pgm", "--step-deg", "3"}), 2);
  EXPECT_EQ(run({few, "--step-deg", "3", "--measure", "colour"}), 2);
}

TEST(JunctionCli, ClassifiesAFullTurn) {
  // 12 frames 30 degrees apart, textured (open) at 90 and 270 degrees only.
  const std::string d = temp_dir("turn");
  for (int k = 0; k < 12; ++k) {
    write_pgm(d + "/frame_00" + (k < 10 ? "0" : "") + std::to_string(k) + ".pgm", 160, 120, k == 3 || k == 9 ? 12 : 0);
  }
  testing::internal::CaptureStdout();
  EXPECT_EQ(run({d, "--step-deg", "30", "--json"}), 0);
  const std::string json = testing::internal::GetCapturedStdout();
  EXPECT_NE(json.find("\"type\": \"M\", \"open_deg\": [90.0, 270.0], \"peaks\": [{"), std::string::npos) << json;
  EXPECT_NE(json.find("\"confidence\": "), std::string::npos) << json;
  // --start-deg is the heading of the first frame: every direction moves by it.
  testing::internal::CaptureStdout();
  EXPECT_EQ(run({d, "--step-deg", "30", "--start-deg", "100"}), 0);
  const std::string line = testing::internal::GetCapturedStdout();
  EXPECT_EQ(line.rfind("M open 10.0 190.0 confidence ", 0), 0u) << line;
}

}  // namespace
}  // namespace lrnav
