// SPDX-License-Identifier: MIT
// Fault injection (issue 8): each fault is injected into a running controller (following a
// corridor at speed), and the test measures in simulated milliseconds how long until the
// watchdog notices, until a zero velocity is commanded and reaches the base's output, and how
// long after the fault clears the robot drives again by itself. Bound: zero within 200 ms.
// The figures printed here ("FAULT ...") are the table in docs/reliability.md.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <memory>

#include "drivers/can/can_base.h"
#include "drivers/can/sim_bus.h"
#include "drivers/p3at/p3at_base.h"
#include "drivers/p3at_sim/sim_controller.h"
#include "drivers/v4l2/fourcc.h"
#include "drivers/v4l2/v4l2_camera.h"
#include "tests/faults/fault_rig.h"
#include "tests/support/fake_hal.h"
#include "tests/v4l2/fake_v4l2_device.h"

namespace lrnav::faults {
namespace {

constexpr double kBoundMs = 200.0;

// ---------------------------------------------------------------- HAL fakes
using lrnav::fakes::FakeBase;
using lrnav::fakes::FakeCamera;

struct FakeRig {
  hal::ManualClock clock;
  RecordingLog log;
  ScriptedPerception perc{clock};
  FakeCamera cam{clock};
  FakeBase base;
  Rig rig{cam, base, clock, perc, log};
  FakeRig() {
    clock.set_us(10'000'000);
    rig.base_zero = [this] { return base.v_ == 0.0f && base.w_ == 0.0f; };
  }
};

void expect_bounded(const Measure& m) {
  EXPECT_GE(m.zero_ms, 0.0) << "never commanded zero";
  EXPECT_LE(m.zero_ms, kBoundMs);
  EXPECT_GE(m.resume_ms, 0.0) << "did not resume by itself";
}

// ---------------------------------------------------------------- camera (V4L2 driver)
struct CameraRig {
  hal::ManualClock clock;
  RecordingLog log;
  ScriptedPerception perc{clock};
  v4l2::testing::FakeV4l2Device dev;
  std::unique_ptr<v4l2::V4l2Camera> cam;
  FakeBase base;
  std::unique_ptr<Rig> rig;
  CameraRig() {
    clock.set_us(10'000'000);
    dev.formats = {v4l2::testing::make_format(v4l2::kFourccGrey, {{160, 120}})};
    v4l2::V4l2Config vc;
    vc.request.width = 160;
    vc.request.height = 120;
    cam = std::make_unique<v4l2::V4l2Camera>(dev, clock, log, vc);
    rig = std::make_unique<Rig>(*cam, base, clock, perc, log);
    rig->base_zero = [this] { return base.v_ == 0.0f && base.w_ == 0.0f; };
  }
};

TEST(Faults, CameraStall) {
  CameraRig r;
  r.rig->drive();
  const Measure m = r.rig->fault(
      "camera stall", [&] { r.dev.stalls = 1 << 30; }, [&] { r.dev.stalls = 0; });
  expect_bounded(m);
  EXPECT_TRUE(r.log.contains("camera_stall raised: commanding zero velocity"));
  EXPECT_TRUE(r.log.contains("camera_stall cleared"));
}

TEST(Faults, CameraRemovedAndReturned) {
  CameraRig r;
  r.rig->drive();
  const Measure m = r.rig->fault(
      "camera removed", [&] { r.dev.unplug(); }, [&] { r.dev.plug(); }, 1500);
  expect_bounded(m);
  EXPECT_TRUE(r.log.contains("camera_stall raised: commanding zero velocity"));
  EXPECT_EQ(r.cam->status().state, hal::CameraState::streaming);
  EXPECT_GE(r.cam->counters().reopens, 1u);
}

TEST(Faults, CorruptFrameBurst) {
  CameraRig r;
  r.rig->drive();
  // Every frame flagged V4L2_BUF_FLAG_ERROR for 600 ms: the driver drops them all.
  const Measure m = r.rig->fault(
      "corrupt frame burst", [&] { r.dev.error_flags.assign(100000, true); }, [&] { r.dev.error_flags.clear(); }, 600);
  expect_bounded(m);
  EXPECT_GE(r.cam->counters().buffer_errors, 10u);
}

TEST(Faults, ShortCorruptBurstDoesNotStop) {
  CameraRig r;
  r.rig->drive();
  // Three bad frames (100 ms) stay under the 150 ms camera timeout: no stop.
  r.dev.error_flags.assign(3, true);
  for (int i = 0; i < 15; ++i) {
    r.rig->tick();
    EXPECT_TRUE(r.rig->forward()) << "tick " << i;
  }
}

// ---------------------------------------------------------------- Pioneer (serial link)
// The Pioneer driver's transport over a socket pair whose other end is the simulated
// controller, stepped in this thread on the manual clock: what the driver writes goes
// straight into the simulator, whose output is written back into the socket.
class LoopbackTransport final : public p3at::Transport {
 public:
  LoopbackTransport(p3at_sim::SimController& sim, hal::ManualClock& clock) : sim_(sim), clock_(clock) {}
  Status open() override {
    if (unplugged) return Status(Errc::io, ENOENT);
    int sv[2];
    if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK, 0, sv) != 0) return Status(Errc::io, errno);
    fd_.reset(sv[0]);
    peer_.reset(sv[1]);
    return {};
  }
  const char* describe() const override { return "loopback"; }
  // The cable is pulled: the driver's next read sees the peer gone.
  void pull() { unplugged = true; peer_.reset(); }
  void replug() { unplugged = false; }
  void pump(int64_t now) {
    if (!peer_.valid()) return;
    sim_.step(now);
    flush();
  }
  bool unplugged = false;

 protected:
  ssize_t write_some(const uint8_t* buf, size_t n) override {
    if (!peer_.valid()) { errno = EPIPE; return -1; }
    sim_.receive(buf, n, clock_.now_us());
    sim_.step(clock_.now_us());  // answers (and the first SIP after OPEN) at once
    flush();
    return static_cast<ssize_t>(n);
  }

 private:
  void flush() {
    uint8_t out[4096];
    for (size_t k = sim_.take_output(out, sizeof out); k > 0; k = sim_.take_output(out, sizeof out))
      if (::write(peer_.get(), out, k) != static_cast<ssize_t>(k)) return;
    // Drain what the driver wrote (the simulator got it through write_some already).
  }
  p3at_sim::SimController& sim_;
  hal::ManualClock& clock_;
  os::UniqueFd peer_;
};

struct PioneerRig {
  hal::ManualClock clock;
  RecordingLog log;
  ScriptedPerception perc{clock};
  FakeCamera cam{clock};
  p3at_sim::SimController sim;
  LoopbackTransport* link = nullptr;
  std::unique_ptr<p3at::P3atBase> base;
  std::unique_ptr<Rig> rig;
  PioneerRig() {
    clock.set_us(10'000'000);
    p3at::P3atConfig pc;
    pc.max_speed_mps = 0.5f;
    auto t = std::make_unique<LoopbackTransport>(sim, clock);
    link = t.get();
    base = std::make_unique<p3at::P3atBase>(pc, log, std::move(t));
    rig = std::make_unique<Rig>(cam, *base, clock, perc, log);
    rig->pump = [this](int64_t now) { link->pump(now); };
    // What the simulated robot is told to do (after its own watchdog and motor state).
    rig->base_zero = [this] { return base->commanded_v() == 0.0f && sim.target_v_mps() == 0.0f &&
                                     sim.target_w_radps() == 0.0f; };
  }
  void start() {
    // The handshake in open() runs on CLOCK_MONOTONIC: the manual clock starts there.
    clock.set_us(monotonic_now());
    rig->drive();
  }
  static int64_t monotonic_now() {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return int64_t{ts.tv_sec} * 1'000'000 + ts.tv_nsec / 1000;
  }
};

TEST(Faults, SerialLineSilent) {
  PioneerRig r;
  r.start();
  const Measure m = r.rig->fault(
      "serial line silent", [&] { r.sim.faults().silent = true; }, [&] { r.sim.faults().silent = false; }, 2000);
  expect_bounded(m);
  EXPECT_TRUE(r.log.contains("base_lost raised: commanding zero velocity"));
  EXPECT_EQ(r.base->link_state(), p3at::LinkState::ready);
}

TEST(Faults, SerialGarbage) {
  PioneerRig r;
  r.start();
  // Only garbage: every packet corrupted and preceded by random bytes.
  const Measure m = r.rig->fault(
      "serial garbage",
      [&] {
        r.sim.faults().corrupt_prob = 1.0;
        r.sim.faults().garbage_prob = 1.0;
      },
      [&] {
        r.sim.faults().corrupt_prob = 0.0;
        r.sim.faults().garbage_prob = 0.0;
      },
      1000);
  expect_bounded(m);
  EXPECT_GT(r.base->status().resyncs, 0u);
}

TEST(Faults, SomeSerialGarbageDoesNotStop) {
  PioneerRig r;
  r.start();
  r.sim.faults().garbage_prob = 0.3;
  r.sim.faults().drop_byte_prob = 0.05;
  int stopped_ticks = 0;
  for (int i = 0; i < 150; ++i) {
    r.rig->tick();
    if (r.rig->zero()) ++stopped_ticks;
  }
  // A lost SIP now and then may cost a momentary stop, never a stretch of them.
  EXPECT_LE(stopped_ticks, 15);
  EXPECT_TRUE(r.rig->until([&] { return r.rig->forward(); }, 1000) >= 0.0);
}

TEST(Faults, BaseLinkLostAndReturned) {
  PioneerRig r;
  r.start();
  const uint32_t connects = r.base->connects();
  // The cable is cut: nothing reaches the robot any more (its own watchdog, 2 s on the
  // simulated controller, stops it); what counts is that lrnav commands zero.
  r.rig->stop_pred = [&] { return r.rig->ctl.telemetry().cmd.v_mps == 0.0f && r.rig->ctl.telemetry().cmd.w_radps == 0.0f; };
  const Measure m = r.rig->fault(
      "base link lost", [&] { r.link->pull(); },
      [&] {
        r.link->replug();
        r.sim.reset_link();
      },
      1500, 8000);
  expect_bounded(m);
  EXPECT_GT(r.base->connects(), connects);
}

// ---------------------------------------------------------------- CANopen drives
struct CanRig {
  hal::ManualClock clock;
  RecordingLog log;
  ScriptedPerception perc{clock};
  FakeCamera cam{clock};
  can::SimDrive left{1}, right{2};
  can::SimCanBus* bus = nullptr;
  std::unique_ptr<can::CanBase> base;
  std::unique_ptr<Rig> rig;
  CanRig() {
    clock.set_us(10'000'000);
    can::CanBaseConfig cc;
    auto b = std::make_unique<can::SimCanBus>(left, right, clock, &clock);
    bus = b.get();
    base = std::make_unique<can::CanBase>(cc, log, std::move(b), &clock);
    rig = std::make_unique<Rig>(cam, *base, clock, perc, log);
    rig->base_zero = [this] { return left.target_velocity() == 0 && right.target_velocity() == 0; };
  }
};

TEST(Faults, CanHeartbeatLost) {
  CanRig r;
  r.rig->drive();
  // The silent drive hears nothing either (it keeps its target until its own heartbeat
  // consumer stops it); the healthy drive must be told zero.
  r.rig->base_zero = [&] { return r.left.target_velocity() == 0; };
  const Measure m = r.rig->fault(
      "CAN heartbeat lost", [&] { r.right.set_silent(true); }, [&] { r.right.set_silent(false); }, 1000, 8000);
  expect_bounded(m);
  EXPECT_TRUE(r.log.contains("base_lost raised: commanding zero velocity"));
}

// ---------------------------------------------------------------- controller-level faults
TEST(Faults, TaskOverrunningItsBudget) {
  FakeRig r;
  r.rig.drive();
  // Perception takes 20 ms per frame against its 8 ms budget: counted, reported, and the
  // robot keeps going (the tick still fits).
  r.perc.burn_us = 20'000;
  r.rig.run_ms(1000);
  const auto& s = r.rig.ctl.scheduler();
  EXPECT_GT(s.stats(s.find("camera")).overruns, 20u);
  EXPECT_EQ(s.stats(s.find("watchdog")).skips, 0u);
  EXPECT_TRUE(r.rig.forward());
  // A hang: one perception call takes 400 ms.
  r.perc.burn_us = 0;
  const Measure m = r.rig.fault(
      "task hang (400 ms)", [&] { r.perc.burn_once_us = 400'000; }, [] {}, 600);
  // A cooperative task cannot be interrupted: zero goes out on the first tick after the hang.
  EXPECT_GE(m.zero_ms, 0.0);
  EXPECT_LE(m.zero_ms, 400.0 + 2 * 33.4);
  EXPECT_GE(m.resume_ms, 0.0);
}

TEST(Faults, ClockJumpsForward) {
  FakeRig r;
  r.rig.drive();
  // The first tick after the jump reads a fresh frame and a fresh base packet before the
  // watchdog looks: no timeout trips, the late tasks are counted as slips.
  const Measure m = r.rig.fault("clock jump +5 s", [&] { r.clock.advance_us(5'000'000); }, [] {}, 300);
  EXPECT_LT(m.zero_ms, 0.0) << "no stop is needed: every input is fresh again in that tick";
  EXPECT_GE(m.resume_ms, 0.0);
}

TEST(Faults, ClockJumpsBackward) {
  FakeRig r;
  r.rig.drive();
  const Measure m = r.rig.fault("clock jump -2 s", [&] { r.clock.set_us(r.clock.now_us() - 2'000'000); }, [] {}, 300);
  EXPECT_GE(m.resume_ms, 0.0);
}

TEST(Faults, PerceptionInvalidForALongStretch) {
  FakeRig r;
  r.rig.cfg.invalid_rotate_max_s = 5.0f;
  r.rig.drive();
  // Frames keep coming but carry no corridor (facing a wall, lights out): translation stops
  // within the perception timeout; turning in place (at most invalid_turn_dps) stays allowed
  // so the explorer can look for the corridor, for invalid_rotate_max_s; then a full stop.
  r.perc.valid = false;
  const double no_translation_ms = r.rig.until([&] { return r.rig.ctl.telemetry().cmd.v_mps == 0.0f && r.base.v_ == 0.0f; }, 1000);
  std::printf("FAULT perception invalid: translation zero after %.1f ms\n", no_translation_ms);
  EXPECT_GE(no_translation_ms, 0.0);
  EXPECT_LE(no_translation_ms, kBoundMs);
  const Measure m = r.rig.fault("perception invalid (full stop)", [] {}, [&] { r.perc.valid = true; }, 6000, 20000);
  std::printf("  explorer state after: %s\n", explore::state_name(r.rig.ctl.telemetry().state));
  EXPECT_GE(m.zero_ms, 0.0);
  EXPECT_LE(m.zero_ms + no_translation_ms, 5000.0 + kBoundMs);
  EXPECT_GE(m.resume_ms, 0.0) << "did not resume by itself (scan, turn, follow)";
  EXPECT_TRUE(r.log.contains("perception_invalid raised: no translation"));
}

TEST(Faults, BatteryLow) {
  FakeRig r;
  r.rig.drive();
  const Measure m = r.rig.fault(
      "battery low", [&] { r.base.battery_v = 10.5f; }, [&] { r.base.battery_v = 12.6f; }, 1000);
  expect_bounded(m);
}

TEST(Faults, StallOrBumper) {
  FakeRig r;
  r.rig.drive();
  // Forward motion stops at once (the watchdog allows no forward command while a stall or
  // bumper bit is set); the explorer backs off (reverse), then scans and follows again.
  r.rig.stop_pred = [&] { return r.rig.ctl.telemetry().cmd.v_mps <= 0.0f && r.base.v_ <= 0.0f; };
  const Measure m = r.rig.fault(
      "bumper", [&] { r.base.bumpers = 0x01; }, [&] { r.base.bumpers = 0; }, 1000, 20000);
  std::printf("  explorer state after: %s\n", explore::state_name(r.rig.ctl.telemetry().state));
  EXPECT_GE(m.zero_ms, 0.0);
  EXPECT_LE(m.zero_ms, kBoundMs);
  EXPECT_GE(m.resume_ms, 0.0) << "did not resume by itself (back off, scan, follow)";
  EXPECT_TRUE(r.log.contains("base_stall raised"));
}

TEST(Faults, CameraStallFake) {
  FakeRig r;
  r.rig.drive();
  const Measure m = r.rig.fault("camera stall (HAL fake)", [&] { r.cam.stall = true; }, [&] { r.cam.stall = false; });
  expect_bounded(m);
}

}  // namespace
}  // namespace lrnav::faults
