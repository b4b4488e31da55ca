// SPDX-License-Identifier: MIT
// The Pioneer driver against the simulated controller over a real pseudo-terminal and over
// loopback TCP: handshake, motion gating and clamping, odometry, sonars, keep-alive, clean
// disconnect, and every misbehaviour (garbage, corrupted checksums, dropped bytes, silence,
// peer close, out-of-order SYNC answers, a controller left open by an earlier client).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>

#include "drivers/p3at/p3at_base.h"
#include "drivers/p3at/transport.h"
#include "drivers/p3at_sim/sim_server.h"
#include "hal/log.h"

namespace lrnav::p3at {
namespace {

using p3at_sim::SimController;
using p3at_sim::SimServer;

enum class Link { pty, tcp };

class CountingLog final : public hal::Log {
 public:
  void write(hal::LogLevel, const char*, const char*) override { ++lines; }
  int lines = 0;
};

class DriverSim : public ::testing::TestWithParam<Link> {
 protected:
  void SetUp() override { start_server({}); }

  void start_server(const p3at_sim::SimConfig& sc) {
    server_ = std::make_unique<SimServer>(sc);
    if (GetParam() == Link::pty) {
      const Status s = server_->serve_pty();
      if (!s) GTEST_SKIP() << "no pseudo-terminals here: " << errc_name(s.code);
      char err[128];
      ASSERT_TRUE(parse_port_spec((std::string("serial:") + server_->slave_path()).c_str(), cfg_.port, err, sizeof err));
    } else {
      const Status s = server_->serve_tcp("127.0.0.1", 0);
      ASSERT_TRUE(s.ok()) << errc_name(s.code);
      char err[128];
      ASSERT_TRUE(parse_port_spec(("tcp:127.0.0.1:" + std::to_string(server_->port())).c_str(), cfg_.port, err, sizeof err));
    }
  }

  void make_base() { base_ = std::make_unique<P3atBase>(cfg_, log_); }

  // Runs update() every 5 ms for ms milliseconds or until pred() holds; returns pred().
  bool run(int ms, const std::function<bool()>& pred = [] { return false; }) {
    const int64_t end = monotonic_us() + int64_t{ms} * 1000;
    while (monotonic_us() < end) {
      base_->update(monotonic_us());
      if (pred()) return true;
      usleep(5000);
    }
    return pred();
  }

  void connect_and_enable() {
    make_base();
    ASSERT_TRUE(base_->open().ok());
    ASSERT_TRUE(base_->enable_motors(true).ok());
    ASSERT_TRUE(run(2000, [&] { return base_->status().state == hal::BaseState::enabled; }))
        << hal::base_state_name(base_->status().state);
  }

  template <class F>
  auto sim(F&& f) {
    return server_->with(std::forward<F>(f));
  }

  P3atConfig cfg_;
  CountingLog log_;
  std::unique_ptr<SimServer> server_;
  std::unique_ptr<P3atBase> base_;
};

TEST_P(DriverSim, ConnectsAndReportsIdentityBatteryAndSonars) {
  sim([](SimController& c) {
    c.set_battery_v(12.6f);
    for (int i = 0; i < 16; ++i) c.set_sonar_range_mm(i, static_cast<uint16_t>(300 + 100 * i));
  });
  make_base();
  ASSERT_TRUE(base_->open().ok());
  EXPECT_EQ(base_->link_state(), LinkState::ready);
  EXPECT_STREQ(base_->info().name.data(), "lrnav-sim");
  EXPECT_STREQ(base_->info().robot_class.data(), "Pioneer");
  EXPECT_STREQ(base_->info().subclass.data(), "p3at");
  EXPECT_EQ(base_->status().state, hal::BaseState::connected);
  EXPECT_FALSE(base_->status().motors_enabled);
  ASSERT_TRUE(run(600, [&] { return base_->sonar(15).valid && base_->sonar(0).valid; }));
  EXPECT_NEAR(base_->status().battery_v, 12.6f, 1e-4f);
  EXPECT_EQ(base_->sonar_count(), 16);
  for (int i = 0; i < 16; ++i) {
    EXPECT_NEAR(base_->sonar(i).range_m, 0.3f + 0.1f * static_cast<float>(i), 1e-4f) << i;
    EXPECT_GT(base_->sonar(i).t_us, 0);
  }
  EXPECT_NEAR(base_->sonar_pose(3).x_m, 0.245f, 1e-6f);
  EXPECT_EQ(base_->sonar_pose(12).heading_deg, 170.0f);
}

TEST_P(DriverSim, NoMotionBeforeTheControllerConfirmsMotors) {
  make_base();
  ASSERT_TRUE(base_->open().ok());
  EXPECT_EQ(base_->command_velocity(0.3f, 0.0f).code, Errc::bad_state);
  run(300);
  EXPECT_EQ(sim([](SimController& c) { return c.target_v_mps(); }), 0.0f);
  // The controller refuses to enable (e-stop pressed): still no motion, and a fault.
  sim([](SimController& c) { c.faults().deaf = true; });
  ASSERT_TRUE(base_->enable_motors(true).ok());
  EXPECT_EQ(base_->command_velocity(0.3f, 0.0f).code, Errc::bad_state);
}

TEST_P(DriverSim, VelocityIsClampedConvertedAndOdometryFollows) {
  cfg_.max_speed_mps = 0.4f;
  cfg_.max_turn_radps = 0.5f;
  connect_and_enable();
  ASSERT_TRUE(base_->command_velocity(3.0f, 0.0f).ok());
  EXPECT_FLOAT_EQ(base_->commanded_v(), 0.4f);
  ASSERT_TRUE(run(300, [&] { return sim([](SimController& c) { return c.target_v_mps(); }) > 0.0f; }));
  EXPECT_NEAR(sim([](SimController& c) { return c.target_v_mps(); }), 0.4f, 1e-6f);
  run(2000);
  ASSERT_TRUE(base_->command_velocity(0.0f, 0.0f).ok());
  run(2000);
  const double sx = sim([](SimController& c) { return c.x_m(); });
  EXPECT_GT(sx, 0.5);
  EXPECT_NEAR(base_->odometry().x_m, sx, 0.01);
  EXPECT_NEAR(base_->odometry().y_m, 0.0, 0.005);
  // Turn left (CCW, positive): clamped to 0.5 rad/s = 29 deg/s.
  ASSERT_TRUE(base_->command_velocity(0.0f, 2.0f).ok());
  ASSERT_TRUE(run(300, [&] { return sim([](SimController& c) { return c.target_w_radps(); }) > 0.0f; }));
  EXPECT_NEAR(sim([](SimController& c) { return c.target_w_radps(); }), 29.0f * static_cast<float>(M_PI) / 180.0f,
              1e-4f);
  run(1500);
  EXPECT_GT(base_->odometry().theta_rad, 0.3);
  EXPECT_GT(base_->odometry().w_radps, 0.3f);
  // Compare poses only once the robot stands still: while it turns the SIP lags by up to
  // one period.
  ASSERT_TRUE(base_->command_velocity(0.0f, 0.0f).ok());
  run(800);
  EXPECT_NEAR(base_->odometry().theta_rad, sim([](SimController& c) { return c.theta_rad(); }), 0.01);
  EXPECT_EQ(base_->command_velocity(NAN, 0.0f).code, Errc::invalid_argument);
  EXPECT_EQ(base_->commanded_w(), 0.0f);
}

TEST_P(DriverSim, PulseKeepsTheWatchdogQuietWhenIdle) {
  connect_and_enable();
  const uint32_t pulses0 = sim([](SimController& c) { return c.counters().pulses; });
  run(3000);
  EXPECT_GE(sim([](SimController& c) { return c.counters().pulses; }) - pulses0, 4u);
  EXPECT_EQ(sim([](SimController& c) { return c.counters().watchdog_trips; }), 0u);
  EXPECT_EQ(base_->status().state, hal::BaseState::enabled);
}

TEST_P(DriverSim, CleanDisconnectDisablesMotorsAndCloses) {
  connect_and_enable();
  ASSERT_TRUE(base_->command_velocity(0.2f, 0.0f).ok());
  run(300);
  base_->close();
  usleep(100000);
  EXPECT_EQ(sim([](SimController& c) { return c.counters().closes; }), 1u);
  EXPECT_FALSE(sim([](SimController& c) { return c.motors_enabled(); }));
  EXPECT_EQ(sim([](SimController& c) { return c.target_v_mps(); }), 0.0f);
  EXPECT_EQ(base_->status().state, hal::BaseState::disconnected);
}

TEST_P(DriverSim, SilentLineMeansLinkLostAndZeroVelocityWithin200ms) {
  connect_and_enable();
  ASSERT_TRUE(base_->command_velocity(0.3f, 0.2f).ok());
  run(500);
  ASSERT_GT(sim([](SimController& c) { return c.target_v_mps(); }), 0.0f);
  sim([](SimController& c) { c.faults().silent = true; });
  const int64_t t0 = monotonic_us();
  ASSERT_TRUE(run(400, [&] {
    return base_->status().state == hal::BaseState::lost &&
           sim([](SimController& c) { return c.target_v_mps() == 0.0f && c.target_w_radps() == 0.0f; });
  }));
  const int64_t dt_ms = (monotonic_us() - t0) / 1000;
  EXPECT_LE(dt_ms, 200) << "link loss took " << dt_ms << " ms to stop the robot";
  RecordProperty("link_loss_to_zero_velocity_ms", static_cast<int>(dt_ms));
  std::printf("link loss to zero velocity at the controller: %lld ms\n", static_cast<long long>(dt_ms));
  EXPECT_EQ(base_->commanded_v(), 0.0f);
  EXPECT_EQ(base_->command_velocity(0.3f, 0.0f).code, Errc::disconnected);
  // Still silent: the driver gives up on the link and reconnects when the controller speaks.
  run(1500);
  EXPECT_EQ(base_->link_state() == LinkState::ready, false);
  sim([](SimController& c) { c.faults().silent = false; });
  ASSERT_TRUE(run(6000, [&] { return base_->status().state == hal::BaseState::enabled; }))
      << link_state_name(base_->link_state());
  EXPECT_GE(base_->connects(), 2u);
  EXPECT_GE(base_->status().failures, 2u);
  ASSERT_TRUE(base_->command_velocity(0.1f, 0.0f).ok());
}

TEST_P(DriverSim, OneMissedSipIsAMomentaryStopNotAReconnect) {
  connect_and_enable();
  sim([](SimController& c) { c.faults().corrupt_next = 2; });
  run(800);
  EXPECT_EQ(base_->connects(), 1u);
  EXPECT_EQ(base_->status().state, hal::BaseState::enabled);
  EXPECT_GE(base_->status().resyncs, 2u);
}

TEST_P(DriverSim, GarbageCorruptionAndDroppedBytesLeaveItRunningAndResynchronised) {
  connect_and_enable();
  ASSERT_TRUE(base_->command_velocity(0.2f, 0.0f).ok());
  sim([](SimController& c) {
    c.faults().garbage_prob = 0.3;
    c.faults().corrupt_prob = 0.2;
    c.faults().drop_byte_prob = 0.2;
  });
  double last_x = base_->odometry().x_m;
  bool jumped = false;
  const int64_t end = monotonic_us() + 3000000;
  while (monotonic_us() < end) {
    base_->update(monotonic_us());
    if (base_->status().state == hal::BaseState::enabled) base_->command_velocity(0.2f, 0.0f);
    const double x = base_->odometry().x_m;
    if (std::abs(x - last_x) > 0.1) jumped = true;
    last_x = x;
    usleep(5000);
  }
  EXPECT_FALSE(jumped) << "odometry jumped: a corrupted SIP got through";
  EXPECT_GT(base_->status().resyncs, 5u);
  sim([](SimController& c) {
    c.faults().garbage_prob = 0.0;
    c.faults().corrupt_prob = 0.0;
    c.faults().drop_byte_prob = 0.0;
    c.inject_garbage(500);
  });
  ASSERT_TRUE(run(3000, [&] { return base_->status().state == hal::BaseState::enabled; }));
  ASSERT_TRUE(base_->command_velocity(0.0f, 0.0f).ok());
  run(1500);
  EXPECT_NEAR(base_->odometry().x_m, sim([](SimController& c) { return c.x_m(); }), 0.01);
}

TEST_P(DriverSim, OutOfOrderSyncAnswerRestartsTheHandshake) {
  sim([](SimController& c) { c.faults().out_of_order_syncs = 2; });
  make_base();
  ASSERT_TRUE(base_->open().ok());
  EXPECT_GE(base_->status().failures, 2u);
  EXPECT_EQ(base_->link_state(), LinkState::ready);
}

TEST_P(DriverSim, GarbageDuringTheHandshake) {
  sim([](SimController& c) {
    c.faults().garbage_prob = 1.0;
    c.faults().drop_next_bytes = 2;  // the first SYNC0 answer arrives broken
  });
  make_base();
  ASSERT_TRUE(base_->open().ok());
  sim([](SimController& c) { c.faults().garbage_prob = 0.0; });
  EXPECT_GT(base_->status().resyncs, 0u);
}

TEST_P(DriverSim, NoAnswerMeansOpenTimesOut) {
  sim([](SimController& c) { c.faults().deaf = true; });
  cfg_.connect_timeout_ms = 800;
  make_base();
  const int64_t t0 = monotonic_us();
  EXPECT_EQ(base_->open().code, Errc::timeout);
  EXPECT_LT((monotonic_us() - t0) / 1000, 1500);
  EXPECT_GE(base_->status().failures, 1u);
  EXPECT_EQ(base_->status().state, hal::BaseState::disconnected);
}

TEST_P(DriverSim, ConfigRequestAndHostBaud) {
  cfg_.request_config = true;
  cfg_.host_baud = 38400;
  make_base();
  ASSERT_TRUE(base_->open().ok());
  ASSERT_TRUE(run(300, [&] { return base_->config_received(); }));
  if (GetParam() == Link::pty) {
    EXPECT_EQ(sim([](SimController& c) { return c.host_baud_code(); }), 2);
  }
  ASSERT_TRUE(base_->enable_motors(true).ok());
  EXPECT_TRUE(run(2000, [&] { return base_->status().state == hal::BaseState::enabled; }));
}

TEST_P(DriverSim, ControllerLeftOpenByAnEarlierClientIsClosedAndReopened) {
  // An earlier client opened the controller and vanished without CLOSE.
  std::unique_ptr<Transport> t;
  if (GetParam() == Link::pty)
    t = std::make_unique<SerialTransport>(cfg_.port.path.data(), 9600);
  else
    t = std::make_unique<TcpTransport>("127.0.0.1", cfg_.port.port);
  ASSERT_TRUE(t->open().ok());
  for (Cmd c : {Cmd::sync0, Cmd::sync1, Cmd::sync2, kOpen}) {
    const Packet p = encode_command(c);
    ASSERT_TRUE(t->write(p.data(), p.size).ok());
    usleep(50000);
  }
  ASSERT_EQ(sim([](SimController& c) { return c.link_state(); }), p3at_sim::SimLinkState::open);
  t->close();
  make_base();
  ASSERT_TRUE(base_->open().ok());
  EXPECT_EQ(base_->link_state(), LinkState::ready);
}

TEST_P(DriverSim, OldFirmwareDistanceUnits) {
  server_.reset();
  p3at_sim::SimConfig sc;
  sc.distance_unit_mm = 0.465;
  start_server(sc);
  cfg_.distance_unit_mm = 0.465;
  connect_and_enable();
  ASSERT_TRUE(base_->command_velocity(0.5f, 0.0f).ok());
  run(2500);  // 2.5 m of counts at 0.465 mm: the 15-bit counter (15.2 m) stays inside one wrap
  ASSERT_TRUE(base_->command_velocity(0.0f, 0.0f).ok());
  run(2500);
  EXPECT_NEAR(base_->odometry().x_m, sim([](SimController& c) { return c.x_m(); }), 0.005);
}

TEST_P(DriverSim, OdometryIntegratesAcrossCounterWraps) {
  // Start near the top of the 15-bit counter so the first metre wraps it.
  sim([](SimController& c) { c.set_pose(32.5, 0.0, 0.0); });
  connect_and_enable();
  const double x0 = base_->odometry().x_m;
  ASSERT_TRUE(base_->command_velocity(0.5f, 0.0f).ok());
  run(2500);
  ASSERT_TRUE(base_->command_velocity(0.0f, 0.0f).ok());
  run(2500);
  const double moved_sim = sim([](SimController& c) { return c.x_m(); }) - 32.5;
  EXPECT_GT(moved_sim, 0.5);
  EXPECT_NEAR(base_->odometry().x_m - x0, moved_sim, 0.01);
}

INSTANTIATE_TEST_SUITE_P(Links, DriverSim, ::testing::Values(Link::pty, Link::tcp),
                         [](const ::testing::TestParamInfo<Link>& i) { return i.param == Link::pty ? "pty" : "tcp"; });

class DriverTcpOnly : public DriverSim {};

TEST_P(DriverTcpOnly, PeerCloseIsLostThenReconnect) {
  connect_and_enable();
  server_->kick_client();
  ASSERT_TRUE(run(500, [&] { return base_->status().state == hal::BaseState::lost; }));
  ASSERT_TRUE(run(5000, [&] { return base_->status().state == hal::BaseState::enabled; }))
      << link_state_name(base_->link_state());
  EXPECT_EQ(base_->connects(), 2u);
  EXPECT_EQ(server_->clients_accepted(), 2u);
}

INSTANTIATE_TEST_SUITE_P(Tcp, DriverTcpOnly, ::testing::Values(Link::tcp),
                         [](const ::testing::TestParamInfo<Link>&) { return "tcp"; });

}  // namespace
}  // namespace lrnav::p3at
