// SPDX-License-Identifier: MIT
// The driver's state machine against the fake syscall layer: negotiation, streaming,
// stalls, loss and reopen with backoff, corrupt frames, and no heap after start().
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "drivers/v4l2/v4l2_camera.h"
#include "tests/v4l2/alloc_counter.h"
#include "tests/v4l2/fake_v4l2_device.h"
#include "tests/v4l2/jpeg_test_data.h"

namespace lrnav::v4l2 {
namespace {

using testing::FakeV4l2Device;
using testing::make_format;

class RecordingLog final : public hal::Log {
 public:
  RecordingLog() { threshold = hal::LogLevel::debug; }
  void write(hal::LogLevel level, const char*, const char* message) override {
    lines.push_back(message);
    if (level <= hal::LogLevel::warning) ++problems;
  }
  bool contains(const std::string& s) const {
    for (const std::string& l : lines)
      if (l.find(s) != std::string::npos) return true;
    return false;
  }
  std::vector<std::string> lines;
  int problems = 0;
};

struct Rig {
  FakeV4l2Device dev;
  hal::ManualClock clock;
  RecordingLog log;
  V4l2Config cfg;
  std::unique_ptr<V4l2Camera> cam;
  Rig() {
    dev.formats = {make_format(kFourccYuyv, {{640, 480}, {320, 240}}), make_format(kFourccMjpeg, {{640, 480}})};
    clock.set_us(5'000'000);
  }
  V4l2Camera& make() {
    cam = std::make_unique<V4l2Camera>(dev, clock, log, cfg);
    return *cam;
  }
};

TEST(V4l2Camera, StartNegotiatesAndStreams) {
  Rig r;
  r.dev.bytesperline_pad = 64;
  V4l2Camera& cam = r.make();
  ASSERT_TRUE(cam.start().ok()) << cam.last_error();
  EXPECT_EQ(cam.status().state, hal::CameraState::streaming);
  EXPECT_EQ(cam.stream().fourcc, kFourccYuyv);  // GREY not offered: YUYV is next
  EXPECT_EQ(cam.stream().width, 640u);
  EXPECT_EQ(cam.stream().bytesperline, 640u * 2 + 64);
  EXPECT_EQ(cam.stream().n_buffers, 4u);
  EXPECT_EQ(r.dev.requested_buffers, 4u);
  EXPECT_EQ(r.dev.s_parms, 1);
  EXPECT_EQ(cam.stream().interval.den, 30u);
  hal::CapturedFrame f;
  for (int i = 0; i < 10; ++i) {
    ASSERT_TRUE(cam.next_frame(f, 200).ok());
    EXPECT_EQ(f.sequence, static_cast<uint32_t>(i));
    EXPECT_EQ(f.t_us, 1'000'000 + i * 33'333);  // the buffer's monotonic timestamp
  }
  // The default pattern: luma (x + 2y) & 255 sampled at x = 20c+10, y = 20r+10.
  for (int row = 0; row < NavFrame::kHeight; ++row)
    for (int c = 0; c < NavFrame::kWidth; ++c) ASSERT_EQ(f.frame.at(c, row), ((20 * c + 10) + 2 * (20 * row + 10)) & 255);
  EXPECT_EQ(cam.status().frames, 10u);
  EXPECT_GE(r.dev.qbufs, 14);  // 4 initial + one requeue per frame
  cam.stop();
  EXPECT_EQ(cam.status().state, hal::CameraState::closed);
  EXPECT_FALSE(r.dev.is_open());
  EXPECT_EQ(cam.next_frame(f, 200).code, Errc::bad_state);
}

TEST(V4l2Camera, MissingDeviceIsNoDevice) {
  Rig r;
  r.dev.unplug();
  V4l2Camera& cam = r.make();
  const Status s = cam.start();
  EXPECT_EQ(s.code, Errc::no_device);
  EXPECT_EQ(s.sys_errno, ENOENT);
  EXPECT_EQ(cam.status().state, hal::CameraState::closed);
  EXPECT_NE(std::string(cam.last_error()).find("cannot open /dev/video0"), std::string::npos) << cam.last_error();
  // Plugged in later: start() works.
  r.dev.plug();
  EXPECT_TRUE(cam.start().ok());
}

TEST(V4l2Camera, NotACaptureDeviceFails) {
  Rig r;
  r.dev.caps = V4L2_CAP_VIDEO_OUTPUT | V4L2_CAP_STREAMING;
  r.dev.card = "an output";
  V4l2Camera& cam = r.make();
  EXPECT_EQ(cam.start().code, Errc::not_supported);
  EXPECT_EQ(cam.status().state, hal::CameraState::failed);
  const std::string e = cam.last_error();
  EXPECT_NE(e.find("not a video capture device"), std::string::npos) << e;
  EXPECT_NE(e.find("an output"), std::string::npos) << e;
  hal::CapturedFrame f;
  EXPECT_EQ(cam.next_frame(f, 200).code, Errc::not_supported);
  EXPECT_FALSE(r.dev.is_open());
}

TEST(V4l2Camera, NoAcceptableFormatListsWhatTheDeviceOffers) {
  Rig r;
  r.dev.formats = {make_format(fourcc('U', 'Y', 'V', 'Y'), {{640, 480}, {1280, 720}}),
                   make_format(fourcc('R', 'G', 'B', '3'), {{320, 240}})};
  V4l2Camera& cam = r.make();
  EXPECT_EQ(cam.start().code, Errc::not_supported);
  EXPECT_EQ(cam.status().state, hal::CameraState::failed);
  const std::string e = cam.last_error();
  EXPECT_NE(e.find("no acceptable format"), std::string::npos) << e;
  EXPECT_NE(e.find("GREY,YUYV,MJPG"), std::string::npos) << e;
  EXPECT_NE(e.find("UYVY 640x480 1280x720"), std::string::npos) << e;
  EXPECT_NE(e.find("RGB3 320x240"), std::string::npos) << e;
  EXPECT_TRUE(r.log.contains("no acceptable format"));
}

TEST(V4l2Camera, ConfigurablePreferenceList) {
  Rig r;
  r.cfg.request.formats = {kFourccMjpeg, 0, 0, 0};
  r.cfg.request.n_formats = 1;
  const std::vector<uint8_t> jpeg =
      testing::compress_jpeg(testing::make_grey(640, 480, [](int x, int) { return x / 3; }), 640, 480, 85);
  r.dev.generator = [&](const v4l2_pix_format&, uint32_t, uint8_t* dst, size_t cap) {
    std::memcpy(dst, jpeg.data(), std::min(cap, jpeg.size()));
    return jpeg.size();
  };
  V4l2Camera& cam = r.make();
  ASSERT_TRUE(cam.start().ok()) << cam.last_error();
  EXPECT_EQ(cam.stream().fourcc, kFourccMjpeg);
  EXPECT_EQ(cam.stream().jpeg_scale.den, 8);
  hal::CapturedFrame f;
  ASSERT_TRUE(cam.next_frame(f, 200).ok());
  EXPECT_NEAR(f.frame.at(16, 12), (20 * 16 + 10) / 3, 4);
}

TEST(V4l2Camera, StallIsReportedAtOnceAndTheStreamRestarted) {
  Rig r;
  V4l2Camera& cam = r.make();
  ASSERT_TRUE(cam.start().ok());
  hal::CapturedFrame f;
  ASSERT_TRUE(cam.next_frame(f, 200).ok());
  r.dev.stalls = 1;
  r.dev.clock = &r.clock;
  const int64_t t0 = r.clock.now_us();
  EXPECT_EQ(cam.next_frame(f, -1).code, Errc::timeout);  // -1: the configured 200 ms
  EXPECT_EQ(r.clock.now_us() - t0, 200'000);             // reported when the wait ends, not later
  EXPECT_EQ(cam.status().state, hal::CameraState::stalled);
  EXPECT_EQ(cam.status().stalls, 1u);
  EXPECT_EQ(r.dev.stream_offs, 0);  // reported first; the restart comes on the next call
  EXPECT_TRUE(r.log.contains("no frame within 200 ms"));
  ASSERT_TRUE(cam.next_frame(f, 200).ok());
  EXPECT_EQ(r.dev.stream_offs, 1);
  EXPECT_EQ(r.dev.stream_ons, 2);
  EXPECT_EQ(cam.status().state, hal::CameraState::streaming);
  EXPECT_EQ(cam.status().restarts, 1u);
  EXPECT_EQ(cam.counters().consecutive_stalls, 0u);
}

TEST(V4l2Camera, RepeatedStallsEscalateToAReopen) {
  Rig r;
  r.cfg.stalls_before_reopen = 3;
  V4l2Camera& cam = r.make();
  ASSERT_TRUE(cam.start().ok());
  hal::CapturedFrame f;
  r.dev.stalls = 3;
  EXPECT_EQ(cam.next_frame(f, 200).code, Errc::timeout);
  EXPECT_EQ(cam.next_frame(f, 200).code, Errc::timeout);  // restart, stalls again
  EXPECT_EQ(cam.next_frame(f, 200).code, Errc::timeout);  // restart, stalls again
  EXPECT_EQ(r.dev.opens, 1);
  ASSERT_TRUE(cam.next_frame(f, 200).ok());  // third in a row: reopen, then a frame
  EXPECT_EQ(r.dev.opens, 2);
  EXPECT_EQ(cam.status().stalls, 3u);
  EXPECT_EQ(cam.status().restarts, 3u);
  EXPECT_EQ(cam.status().state, hal::CameraState::streaming);
}

TEST(V4l2Camera, LostDeviceIsReopenedWithBackoff) {
  Rig r;
  V4l2Camera& cam = r.make();
  ASSERT_TRUE(cam.start().ok());
  hal::CapturedFrame f;
  ASSERT_TRUE(cam.next_frame(f, 200).ok());
  r.dev.unplug();
  const Status s = cam.next_frame(f, 200);
  EXPECT_EQ(s.code, Errc::no_device);
  EXPECT_EQ(s.sys_errno, ENODEV);
  EXPECT_EQ(cam.status().state, hal::CameraState::lost);
  EXPECT_FALSE(r.dev.is_open());  // fd and mappings released, so the module can be unloaded
  EXPECT_TRUE(r.log.contains("device lost during VIDIOC_DQBUF"));
  const int problems_after_loss = r.log.problems;

  // Reopen attempts at 100, 200, 400, 800 ms intervals (the manual clock moves when the
  // driver sleeps). Each call waits at most its timeout.
  std::vector<int64_t> attempts;
  int64_t t_lost = r.clock.now_us();
  for (int i = 0; i < 40 && attempts.size() < 4; ++i) {
    const int opens = r.dev.opens;
    const int64_t before = r.clock.now_us();
    EXPECT_EQ(cam.next_frame(f, 50).code, Errc::no_device);
    EXPECT_LE(r.clock.now_us() - before, 50'000);
    if (r.dev.opens != opens) attempts.push_back(r.clock.now_us() - t_lost);
    if (r.dev.opens != opens) t_lost = r.clock.now_us();
  }
  // Missing device on open() is ENOENT: opens does not count failures; use open_failures.
  EXPECT_GE(cam.counters().open_failures, 4u);
  EXPECT_EQ(r.log.problems, problems_after_loss) << "reopen failures must not flood the log";

  r.dev.plug();
  Status back{};
  for (int i = 0; i < 100; ++i) {
    back = cam.next_frame(f, 100);
    if (back.ok()) break;
  }
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(cam.status().state, hal::CameraState::streaming);
  EXPECT_EQ(cam.counters().reopens, 1u);
  EXPECT_GE(cam.status().restarts, 1u);
  EXPECT_TRUE(r.log.contains("device back"));
}

TEST(V4l2Camera, NoFrameRightAfterAReopenIsNotAStall) {
  Rig r;
  V4l2Camera& cam = r.make();
  ASSERT_TRUE(cam.start().ok());
  hal::CapturedFrame f;
  r.dev.unplug();
  ASSERT_EQ(cam.next_frame(f, 200).code, Errc::no_device);
  r.dev.plug();
  r.dev.stalls = 1;  // the reopened stream is slow to deliver its first frame
  EXPECT_EQ(cam.next_frame(f, 200).code, Errc::timeout);
  EXPECT_EQ(cam.status().state, hal::CameraState::streaming);
  EXPECT_EQ(cam.status().stalls, 0u);
  EXPECT_EQ(cam.counters().reopens, 1u);
  EXPECT_TRUE(cam.next_frame(f, 200).ok());
}

TEST(V4l2Camera, BackoffDoublesUpToTheCap) {
  Backoff b(100'000, 1'000'000);
  EXPECT_EQ(b.next_delay_us(), 100'000);
  EXPECT_EQ(b.next_delay_us(), 200'000);
  EXPECT_EQ(b.next_delay_us(), 400'000);
  EXPECT_EQ(b.next_delay_us(), 800'000);
  EXPECT_EQ(b.next_delay_us(), 1'000'000);
  EXPECT_EQ(b.next_delay_us(), 1'000'000);
  b.reset();
  EXPECT_EQ(b.next_delay_us(), 100'000);
}

TEST(V4l2Camera, BackoffScheduleWhileLost) {
  Rig r;
  V4l2Camera& cam = r.make();
  ASSERT_TRUE(cam.start().ok());
  hal::CapturedFrame f;
  r.dev.unplug();
  ASSERT_EQ(cam.next_frame(f, 200).code, Errc::no_device);
  const int64_t t0 = r.clock.now_us();
  std::vector<int64_t> at;
  uint32_t fails = cam.counters().open_failures;
  for (int i = 0; i < 200 && at.size() < 5; ++i) {
    (void)cam.next_frame(f, 20);
    if (cam.counters().open_failures != fails) {
      fails = cam.counters().open_failures;
      at.push_back((r.clock.now_us() - t0) / 1000);
    }
  }
  ASSERT_EQ(at.size(), 5u);
  EXPECT_EQ(at[0], 100);               // first attempt 100 ms after the loss
  EXPECT_EQ(at[1] - at[0], 200);       // then 200, 400, 800, 1600
  EXPECT_EQ(at[2] - at[1], 400);
  EXPECT_EQ(at[3] - at[2], 800);
  EXPECT_EQ(at[4] - at[3], 1600);
}

TEST(V4l2Camera, CorruptMjpegFramesAreCountedAndSkipped) {
  Rig r;
  r.dev.formats = {make_format(kFourccMjpeg, {{640, 480}})};
  const std::vector<uint8_t> good =
      testing::compress_jpeg(testing::make_grey(640, 480, [](int, int y) { return y / 2; }), 640, 480, 85);
  r.dev.generator = [&](const v4l2_pix_format&, uint32_t seq, uint8_t* dst, size_t cap) {
    if (seq % 3 == 1) {  // every third frame cut short
      std::memcpy(dst, good.data(), good.size() / 3);
      return good.size() / 3;
    }
    std::memcpy(dst, good.data(), std::min(cap, good.size()));
    return good.size();
  };
  V4l2Camera& cam = r.make();
  ASSERT_TRUE(cam.start().ok());
  hal::CapturedFrame f;
  for (int i = 0; i < 6; ++i) {
    ASSERT_TRUE(cam.next_frame(f, 200).ok());
    EXPECT_NE(f.sequence % 3, 1u);
  }
  EXPECT_EQ(cam.status().frames, 6u);
  EXPECT_EQ(cam.status().corrupt, 3u);  // sequences 1, 4, 7
  EXPECT_TRUE(r.log.contains("corrupt MJPEG frame skipped"));
}

TEST(V4l2Camera, ErrorFlaggedBuffersAreSkipped) {
  Rig r;
  r.dev.error_flags = {true, false};
  V4l2Camera& cam = r.make();
  ASSERT_TRUE(cam.start().ok());
  hal::CapturedFrame f;
  ASSERT_TRUE(cam.next_frame(f, 200).ok());
  EXPECT_EQ(f.sequence, 1u);
  EXPECT_EQ(cam.counters().buffer_errors, 1u);
}

TEST(V4l2Camera, NoHeapAfterStreamingStarts) {
  for (uint32_t code : {kFourccYuyv, kFourccGrey, kFourccMjpeg}) {
    Rig r;
    r.dev.formats = {make_format(code, {{640, 480}})};
    const std::vector<uint8_t> jpeg =
        testing::compress_jpeg(testing::make_grey(640, 480, [](int x, int y) { return x ^ y; }), 640, 480, 80);
    if (code == kFourccMjpeg)
      r.dev.generator = [&](const v4l2_pix_format&, uint32_t, uint8_t* dst, size_t cap) {
        std::memcpy(dst, jpeg.data(), std::min(cap, jpeg.size()));
        return jpeg.size();
      };
    // A log that formats (threshold debug) but keeps nothing: RecordingLog would allocate.
    hal::NullLog quiet;
    quiet.threshold = hal::LogLevel::debug;
    V4l2Camera cam_(r.dev, r.clock, quiet, r.cfg);
    V4l2Camera& cam = cam_;
    ASSERT_TRUE(cam.start().ok());
    hal::CapturedFrame f;
    ASSERT_TRUE(cam.next_frame(f, 200).ok());
    // The fake itself allocates nothing per frame either (its buffers exist since REQBUFS).
    const long before = testing::allocations();
    for (int i = 0; i < 20; ++i) ASSERT_TRUE(cam.next_frame(f, 200).ok());
    r.dev.stalls = 1;
    EXPECT_EQ(cam.next_frame(f, 200).code, Errc::timeout);
    ASSERT_TRUE(cam.next_frame(f, 200).ok());  // stream restart
    EXPECT_EQ(testing::allocations() - before, 0) << fourcc_name(code).s;
  }
}

}  // namespace
}  // namespace lrnav::v4l2
