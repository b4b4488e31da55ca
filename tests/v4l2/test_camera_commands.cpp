// SPDX-License-Identifier: MIT
// lrnav camera / lrnav record: bad arguments are named and exit 2; device problems exit 1.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "firmware/camera_options.h"
#include "firmware/commands.h"
#include "hal/clock.h"
#include "tests/v4l2/fake_v4l2_device.h"

namespace lrnav::fw {
namespace {

int run(int (*cmd)(int, char**), std::vector<std::string> args, std::string* err = nullptr) {
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  ::testing::internal::CaptureStderr();
  const int rc = cmd(static_cast<int>(argv.size()), argv.data());
  const std::string e = ::testing::internal::GetCapturedStderr();
  if (err) *err = e;
  return rc;
}

TEST(CameraCommands, BadArgumentsAreNamedAndExit2) {
  std::string e;
  EXPECT_EQ(run(cmd_camera, {"lrnav", "camera"}, &e), 2);
  EXPECT_NE(e.find("'--device' is required"), std::string::npos) << e;
  EXPECT_EQ(run(cmd_camera, {"lrnav", "camera", "--device", "/dev/video0", "--formats", "GREY,RGB3"}, &e), 2);
  EXPECT_NE(e.find("'RGB3'"), std::string::npos) << e;
  EXPECT_EQ(run(cmd_camera, {"lrnav", "camera", "--device", "/dev/video0", "--size", "20x10"}, &e), 2);
  EXPECT_NE(e.find("'--size'"), std::string::npos) << e;
  EXPECT_EQ(run(cmd_camera, {"lrnav", "camera", "--device", "/dev/video0", "--fps", "fast"}, &e), 2);
  EXPECT_NE(e.find("'--fps'"), std::string::npos) << e;
  EXPECT_EQ(run(cmd_camera, {"lrnav", "camera", "--device", "/dev/video0", "--bogus"}, &e), 2);
  EXPECT_NE(e.find("unknown option '--bogus'"), std::string::npos) << e;
  EXPECT_EQ(run(cmd_record, {"lrnav", "record", "--device", "/dev/video0", "--out", "/tmp/x"}, &e), 2);
  EXPECT_NE(e.find("'--frames' is required"), std::string::npos) << e;
  EXPECT_EQ(run(cmd_record, {"lrnav", "record", "--device", "/dev/video0", "--frames", "0", "--out", "/tmp/x"}, &e), 2);
  EXPECT_NE(e.find("'--frames'"), std::string::npos) << e;
  EXPECT_EQ(run(cmd_record, {"lrnav", "record", "--device", "/dev/video0", "--frames", "3"}, &e), 2);
  EXPECT_NE(e.find("'--out' is required"), std::string::npos) << e;
  EXPECT_EQ(run(cmd_record, {"lrnav", "record", "--device", "/dev/video0", "--frames", "3", "--out",
                             "/proc/no/such/dir"},
                &e),
            2);
  EXPECT_NE(e.find("cannot create folder"), std::string::npos) << e;
  EXPECT_EQ(run(cmd_camera, {"lrnav", "camera", "--help"}), 0);
}

TEST(CameraCommands, DeviceProblemsExit1WithTheReason) {
  std::string e;
  EXPECT_EQ(run(cmd_camera, {"lrnav", "camera", "--device", "/dev/lrnav-no-such-video"}, &e), 1);
  EXPECT_NE(e.find("cannot open /dev/lrnav-no-such-video: No such file or directory"), std::string::npos) << e;
  EXPECT_EQ(run(cmd_camera, {"lrnav", "camera", "--device", "/dev/null"}, &e), 1);
  // Natively: "is not a V4L2 device" (ENOTTY); under qemu-user the ioctl may not be emulated.
  EXPECT_NE(e.find("/dev/null"), std::string::npos) << e;
  if (std::string(LRNAV_EMULATOR).empty()) {
    EXPECT_NE(e.find("/dev/null is not a V4L2 device"), std::string::npos) << e;
  }
  const std::string out = std::string(LRNAV_BINARY_DIR) + "/tests/v4l2/record-missing";
  EXPECT_EQ(run(cmd_record, {"lrnav", "record", "--device", "/dev/lrnav-no-such-video", "--frames", "3", "--out", out}, &e), 1);
  EXPECT_NE(e.find("cannot open"), std::string::npos) << e;
}

TEST(CameraCommands, FormatListAndSizeParsing) {
  v4l2::FormatRequest req;
  char bad[32] = {};
  ASSERT_TRUE(parse_format_list("mjpg,GREY", req, bad, sizeof bad));
  EXPECT_EQ(req.n_formats, 2);
  EXPECT_EQ(req.formats[0], v4l2::kFourccMjpeg);
  EXPECT_FALSE(parse_format_list("GREY,", req, bad, sizeof bad));
  EXPECT_FALSE(parse_format_list("GREY,YUYV,MJPG,JPEG,GREY", req, bad, sizeof bad));
  EXPECT_FALSE(parse_format_list("", req, bad, sizeof bad));
  uint32_t w = 0, h = 0;
  EXPECT_TRUE(parse_size("320x240", w, h));
  EXPECT_EQ(w, 320u);
  EXPECT_EQ(h, 240u);
  EXPECT_FALSE(parse_size("320", w, h));
  EXPECT_FALSE(parse_size("x240", w, h));
  EXPECT_FALSE(parse_size("320x-1", w, h));
}

}  // namespace
}  // namespace lrnav::fw

namespace lrnav::fw {
namespace {

using v4l2::testing::FakeV4l2Device;
using v4l2::testing::make_format;

std::string read_file(const std::string& path) {
  FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return {};
  std::string s;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) s.append(buf, n);
  std::fclose(f);
  return s;
}

TEST(CameraCommands, ReportListsOfferAndChoice) {
  FakeV4l2Device dev;
  dev.card = "Fake QuickCam";
  dev.formats = {make_format(v4l2::kFourccMjpeg, {{1280, 720}, {640, 480}}, {{1, 30}, {1, 15}}),
                 make_format(v4l2::fourcc('R', 'G', 'B', '3'), {{640, 480}})};
  hal::ManualClock clock;
  hal::NullLog log;
  auto cfg = std::make_unique<v4l2::V4l2Config>();
  auto cam = std::make_unique<v4l2::V4l2Camera>(dev, clock, log, *cfg);
  ASSERT_TRUE(cam->probe().ok());
  EXPECT_FALSE(dev.is_open());
  char* text = nullptr;
  size_t len = 0;
  FILE* out = open_memstream(&text, &len);
  EXPECT_EQ(print_camera_report(*cam, out), 0);
  std::fclose(out);
  const std::string s(text, len);
  std::free(text);
  EXPECT_NE(s.find("card:    Fake QuickCam"), std::string::npos) << s;
  EXPECT_NE(s.find("MJPG"), std::string::npos) << s;
  EXPECT_NE(s.find("compressed"), std::string::npos) << s;
  EXPECT_NE(s.find("1280x720  30, 15 fps"), std::string::npos) << s;
  EXPECT_NE(s.find("RGB3"), std::string::npos) << s;
  EXPECT_NE(s.find("[not decoded by lrnav]"), std::string::npos) << s;
  EXPECT_NE(s.find("choice:  MJPG 640x480 at 30 fps, decoded at 1/8 scale (80x60)"), std::string::npos) << s;
}

TEST(CameraCommands, RecordWritesFramesAndCsv) {
  FakeV4l2Device dev;
  dev.formats = {make_format(v4l2::kFourccGrey, {{640, 480}})};
  dev.stalls = 0;
  hal::ManualClock clock;
  hal::NullLog log;
  for (bool full : {false, true}) {
    auto cfg = std::make_unique<v4l2::V4l2Config>();
    cfg->keep_full = full;
    auto cam = std::make_unique<v4l2::V4l2Camera>(dev, clock, log, *cfg);
    const std::string dir = std::string(LRNAV_BINARY_DIR) + "/tests/v4l2/record-" + (full ? "full" : "small");
    ASSERT_EQ(std::system(("rm -rf '" + dir + "' && mkdir -p '" + dir + "'").c_str()), 0);
    dev.sequence = 0;
    ::testing::internal::CaptureStderr();
    const int rc = record_frames(*cam, clock, dir, 3, 200, 1.0);
    const std::string err = ::testing::internal::GetCapturedStderr();
    ASSERT_EQ(rc, 0) << err;
    EXPECT_EQ(read_file(dir + "/frames.csv"),
              "frame,t_s,file\n0,0.000000,frame_000000.pgm\n1,0.033333,frame_000001.pgm\n2,0.066666,frame_000002.pgm\n");
    const std::string pgm = read_file(dir + "/frame_000002.pgm");
    const std::string header = full ? "P5\n640 480\n255\n" : "P5\n32 24\n255\n";
    ASSERT_EQ(pgm.substr(0, header.size()), header);
    ASSERT_EQ(pgm.size(), header.size() + (full ? 640u * 480u : 32u * 24u));
    const auto px = [&](int x, int y, int w) { return static_cast<uint8_t>(pgm[header.size() + static_cast<size_t>(y * w + x)]); };
    if (full) {
      EXPECT_EQ(px(100, 7, 640), (100 + 2 * 7) & 255);  // the fake's ramp, every pixel
    } else {
      EXPECT_EQ(px(3, 2, 32), (70 + 2 * 50) & 255);  // picked at x = 20*3+10, y = 20*2+10
    }
    EXPECT_FALSE(dev.is_open());
  }
}

TEST(CameraCommands, RecordGivesUpWhenNoFrameArrives) {
  FakeV4l2Device dev;
  dev.formats = {make_format(v4l2::kFourccYuyv, {{640, 480}})};
  dev.stalls = 1000;
  hal::ManualClock clock;
  hal::NullLog log;
  dev.clock = &clock;  // each stalled wait lasts its timeout
  auto cfg = std::make_unique<v4l2::V4l2Config>();
  auto cam = std::make_unique<v4l2::V4l2Camera>(dev, clock, log, *cfg);
  const std::string dir = std::string(LRNAV_BINARY_DIR) + "/tests/v4l2/record-stalled";
  ASSERT_EQ(std::system(("mkdir -p '" + dir + "'").c_str()), 0);
  ::testing::internal::CaptureStderr();
  const int rc = record_frames(*cam, clock, dir, 3, 200, 1.0);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(rc, 1);
  EXPECT_NE(err.find("giving up after 0 frames"), std::string::npos) << err;
}

}  // namespace
}  // namespace lrnav::fw
