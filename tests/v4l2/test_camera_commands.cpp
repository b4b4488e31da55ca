// SPDX-License-Identifier: MIT
// lrnav camera / lrnav record: bad arguments are named and exit 2; device problems exit 1.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "firmware/camera_options.h"
#include "firmware/commands.h"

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
  EXPECT_NE(e.find("/dev/null is not a V4L2 device"), std::string::npos) << e;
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
