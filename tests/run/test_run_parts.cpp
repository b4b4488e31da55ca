// SPDX-License-Identifier: MIT
// The parts of `lrnav run` on their own: the configuration mapping (run_setup), the replay
// camera's pacing, the capture-thread camera, and the flight-recorder records.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <string>

#include "drivers/os/flight_recorder.h"
#include "drivers/v4l2/fourcc.h"
#include "drivers/v4l2/monotonic_clock.h"
#include "firmware/replay_camera.h"
#include "firmware/run_recorder.h"
#include "firmware/run_setup.h"
#include "firmware/threaded_camera.h"
#include "run_harness.h"

namespace lrnav::fw {
namespace {

const std::string kDrive = std::string(LRNAV_SHARED_DIR) + "/datasets/corridor-renders/drive_00c";

TEST(RunSetup, MapsTheConfigurationOntoTheController) {
  Config c;
  c.scheduler.tick_hz = 25;
  c.base.max_speed_mps = 0.3;
  c.base.max_turn_dps = 45.0;
  c.base.link_timeout_ms = 120;
  c.camera.stall_timeout_ms = 250;
  c.safety.perception_timeout_ms = 400;
  c.camera.formats = {"MJPG", "GREY"};
  c.camera.device = "/dev/video3";
  c.log.flight_recorder = "fr.bin";
  RunSetup s;
  std::string err;
  ASSERT_TRUE(make_run_setup(c, "/etc/lrnav/lrnav.toml", s, err)) << err;
  EXPECT_EQ(s.controller.tick_budget_us, 40000u);
  EXPECT_FLOAT_EQ(s.controller.frame_rate_hz, 25.0f);
  EXPECT_FLOAT_EQ(s.controller.base_rate_hz, 100.0f);  // four times the tick: link loss noticed sooner
  EXPECT_EQ(s.controller.camera_budget_us, 2000u + 5000u + 500u);
  EXPECT_EQ(s.controller.base_timeout_us, 120000);
  EXPECT_EQ(s.controller.camera_stall_us, 250000);
  EXPECT_EQ(s.controller.perception_timeout_us, 400000);
  EXPECT_EQ(s.controller.camera_wait_ms, 0);
  EXPECT_FLOAT_EQ(s.controller.explorer.max_speed_mps, 0.3f);
  EXPECT_FLOAT_EQ(s.controller.explorer.max_turn_dps, 45.0f);
  EXPECT_LE(s.controller.invalid_turn_dps, 45.0f);
  EXPECT_EQ(s.camera, CameraKind::v4l2);
  EXPECT_STREQ(s.v4l2.device, "/dev/video3");
  ASSERT_EQ(s.v4l2.request.n_formats, 2);
  EXPECT_EQ(s.v4l2.request.formats[0], v4l2::kFourccMjpeg);
  EXPECT_EQ(s.v4l2.request.formats[1], v4l2::kFourccGrey);
  EXPECT_EQ(s.flight_recorder, "/etc/lrnav/fr.bin");
}

TEST(RunSetup, ReplayDeviceAndBadCalibration) {
  Config c;
  c.camera.device = "replay:frames";
  RunSetup s;
  std::string err;
  ASSERT_TRUE(make_run_setup(c, "/srv/robot/dry.toml", s, err)) << err;
  EXPECT_EQ(s.camera, CameraKind::replay);
  EXPECT_EQ(s.replay_dir, "/srv/robot/frames");
  c.perception.calibration_file = "/nonexistent.cal";
  EXPECT_FALSE(make_run_setup(c, "/srv/robot/dry.toml", s, err));
  EXPECT_EQ(err.rfind("perception.calibration_file: ", 0), 0u) << err;
  test::TempDir d("runcal");
  {
    std::FILE* f = std::fopen((d / "bad.cal").c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("# a calibration\nnot_a_key = 1\n", f);
    std::fclose(f);
  }
  c.perception.calibration_file = "bad.cal";
  EXPECT_FALSE(make_run_setup(c, d / "dry.toml", s, err));
  EXPECT_NE(err.find("bad.cal:2: "), std::string::npos) << err;
}

TEST(ReplayCamera, PacesFramesAtTheRateAndStampsThemWithTheClock) {
  if (access(kDrive.c_str(), R_OK) != 0) GTEST_SKIP() << "no frames at " << kDrive;
  v4l2::MonotonicClock clock;
  PacedReplayCamera cam(kDrive, 50.0, clock);
  ASSERT_TRUE(cam.start().ok()) << cam.last_error();
  hal::CapturedFrame f;
  const int64_t t0 = clock.now_us();
  for (int i = 0; i < 6; ++i) {
    const int64_t before = clock.now_us();
    ASSERT_TRUE(cam.next_frame(f, -1).ok()) << cam.last_error();
    EXPECT_GE(f.t_us, before);
    // Never before its slot on the 50 Hz schedule that began at start().
    EXPECT_GE(f.t_us - t0, (i + 1) * 20000 - 100) << "frame " << i;
  }
  EXPECT_EQ(cam.status().frames, 6u);
  // A short wait before the next frame is due: a timeout, no frame used up.
  EXPECT_EQ(cam.next_frame(f, 1).code, Errc::timeout);
  cam.stop();
  EXPECT_EQ(cam.next_frame(f, -1).code, Errc::bad_state);
}

TEST(ThreadedCamera, HandsOverEachFrameOnceWithoutBlocking) {
  if (access(kDrive.c_str(), R_OK) != 0) GTEST_SKIP() << "no frames at " << kDrive;
  v4l2::MonotonicClock clock;
  PacedReplayCamera src(kDrive, 20.0, clock);
  ThreadedCamera cam(src);
  ASSERT_TRUE(cam.start().ok());
  hal::CapturedFrame f;
  EXPECT_EQ(cam.next_frame(f, 0).code, Errc::busy);  // the first frame is 50 ms away
  ASSERT_TRUE(cam.next_frame(f, 500).ok());
  const uint32_t seq = f.sequence;
  EXPECT_EQ(cam.next_frame(f, 0).code, Errc::busy) << "the same frame is not handed out twice";
  ASSERT_TRUE(cam.next_frame(f, 500).ok());
  EXPECT_GT(f.sequence, seq);
  EXPECT_EQ(cam.status().state, hal::CameraState::streaming);
  cam.stop();
  EXPECT_EQ(cam.status().state, hal::CameraState::closed);
}

TEST(ThreadedCamera, AStartFailureComesBackToTheCaller) {
  v4l2::MonotonicClock clock;
  PacedReplayCamera src("/nonexistent/frames", 20.0, clock);
  ThreadedCamera cam(src);
  EXPECT_FALSE(cam.start().ok());
  EXPECT_EQ(cam.status().state, hal::CameraState::failed);
}

TEST(RunRecorder, TicksEventsAndTaskStatisticsReadBack) {
  test::TempDir d("runrec");
  const std::string path = d / "fr.bin";
  os::FlightRecorder fr;
  ASSERT_TRUE(fr.open(path.c_str(), 256, 0).ok());
  RunRecorder rec(fr);
  Telemetry t;
  t.t_us = 1000;
  t.state = explore::State::follow;
  t.perception.valid = t.perception.heading_valid = true;
  t.perception.heading_deg = 3.5f;
  t.cmd.v_mps = 0.25f;
  t.cmd.w_radps = 0.5f;
  t.motion_allowed = true;
  t.n_transitions = 1;
  t.transitions[0] = {900, explore::State::startup, explore::State::follow, explore::Reason::perception_ready};
  hal::BaseStatus bs;
  bs.state = hal::BaseState::enabled;
  bs.motors_enabled = true;
  hal::CameraStatus cs;
  cs.state = hal::CameraState::streaming;
  rec.on_tick(t, bs, cs);
  t.t_us = 2000;
  t.n_transitions = 0;
  t.faults = fault_base_lost;
  t.motion_allowed = false;
  rec.on_tick(t, bs, cs);
  sched::Scheduler s;
  rec.task_stats(s, 3000, 1);
  fr.close();
  os::FlightReadResult r;
  ASSERT_TRUE(os::read_flight_file(path.c_str(), r).ok());
  int ticks = 0, transitions = 0, faults = 0, base = 0, camera = 0, tasks = 0;
  for (const FlightRecord& x : r.records) {
    if (x.kind == FlightKind::tick) {
      ++ticks;
      if (ticks == 1) {
        EXPECT_FLOAT_EQ(x.tick.heading_deg, 3.5f);
        EXPECT_FLOAT_EQ(x.tick.cmd_v_mps, 0.25f);
        EXPECT_NEAR(x.tick.cmd_w_dps, 28.6479f, 1e-3);
        EXPECT_EQ(x.flags & kFlightMotorsEnabled, kFlightMotorsEnabled);
        EXPECT_EQ(x.flags & kFlightProtectiveStop, 0);
      } else {
        EXPECT_EQ(x.tick.faults, static_cast<uint32_t>(fault_base_lost));
        EXPECT_EQ(x.flags & kFlightProtectiveStop, kFlightProtectiveStop);
      }
    }
    if (x.kind == FlightKind::task_stats) {
      ++tasks;
      EXPECT_STREQ(x.task.name, "tick");
    }
    if (x.kind != FlightKind::event) continue;
    switch (static_cast<RunEvent>(x.event.code)) {
      case RunEvent::transition:
        ++transitions;
        EXPECT_STREQ(x.event.text, "startup>follow perception_ready");
        break;
      case RunEvent::fault_raised:
        ++faults;
        EXPECT_EQ(x.event.arg, fault_base_lost);
        break;
      case RunEvent::base_state: ++base; break;
      case RunEvent::camera_state: ++camera; break;
      default: break;
    }
  }
  EXPECT_EQ(ticks, 2);
  EXPECT_EQ(transitions, 1);
  EXPECT_EQ(faults, 1);
  EXPECT_EQ(base, 1);
  EXPECT_EQ(camera, 1);
  EXPECT_EQ(tasks, 1);  // an empty scheduler: only the tick summary
}

}  // namespace
}  // namespace lrnav::fw
