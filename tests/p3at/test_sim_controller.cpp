// SPDX-License-Identifier: MIT
// The simulated controller on its own, bytes in and out with a manual clock: handshake,
// SIP period, commands, watchdog, kinematics and each misbehaviour.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "drivers/p3at/protocol.h"
#include "drivers/p3at/sip.h"
#include "drivers/p3at_sim/sim_controller.h"

namespace lrnav::p3at_sim {
namespace {

using p3at::Cmd;

struct Client {
  SimController sim;
  p3at::PacketParser parser;
  int64_t t = 0;
  std::vector<std::vector<uint8_t>> got;

  explicit Client(const SimConfig& c = {}) : sim(c) {}
  void send(const p3at::Packet& p) { sim.receive(p.data(), p.size, t); }
  void advance(int64_t ms) {
    for (int64_t i = 0; i < ms; ++i) {
      t += 1000;
      sim.step(t);
      uint8_t buf[1024];
      const size_t n = sim.take_output(buf, sizeof buf);
      parser.push(buf, n);
      while (parser.next() == p3at::PacketParser::Result::packet)
        got.emplace_back(parser.payload(), parser.payload() + parser.payload_size());
    }
  }
  void handshake() {
    send(p3at::encode_command(Cmd::sync0));
    advance(1);
    send(p3at::encode_command(Cmd::sync1));
    advance(1);
    send(p3at::encode_command(Cmd::sync2));
    advance(1);
    send(p3at::encode_command(p3at::kOpen));
    advance(1);
  }
  int sips() const {
    int k = 0;
    for (const auto& g : got) k += p3at::is_standard_sip(g[0]) ? 1 : 0;
    return k;
  }
  p3at::Sip last_sip() const {
    p3at::Sip s;
    for (const auto& g : got)
      if (p3at::is_standard_sip(g[0])) p3at::decode_sip(g.data(), g.size(), s);
    return s;
  }
};

TEST(SimController, HandshakeEchoesAndSync2CarriesStrings) {
  Client c;
  c.handshake();
  ASSERT_GE(c.got.size(), 3u);
  EXPECT_EQ(c.got[0], std::vector<uint8_t>{0});
  EXPECT_EQ(c.got[1], std::vector<uint8_t>{1});
  p3at::RobotId id;
  p3at::decode_sync2(c.got[2].data(), c.got[2].size(), id);
  EXPECT_STREQ(id.name.data(), "lrnav-sim");
  EXPECT_STREQ(id.robot_class.data(), "Pioneer");
  EXPECT_STREQ(id.subclass.data(), "p3at");
  EXPECT_EQ(c.sim.link_state(), SimLinkState::open);
}

TEST(SimController, OutOfSequenceSyncIsNotAnswered) {
  Client c;
  c.send(p3at::encode_command(Cmd::sync2));
  c.advance(5);
  EXPECT_TRUE(c.got.empty());
  EXPECT_EQ(c.sim.link_state(), SimLinkState::idle);
}

TEST(SimController, SipsAtTenHertzOnlyWhenOpen) {
  Client c;
  c.advance(500);
  EXPECT_EQ(c.sips(), 0);
  c.handshake();
  c.got.clear();
  c.advance(1000);
  EXPECT_GE(c.sips(), 9);
  EXPECT_LE(c.sips(), 11);
}

TEST(SimController, MotionNeedsEnableAndFollowsUnicycle) {
  Client c;
  c.handshake();
  c.send(p3at::encode_command_int(Cmd::vel, 300));
  c.advance(1000);
  EXPECT_NEAR(c.sim.x_m(), 0.0, 1e-9) << "moved with motors disabled";
  c.send(p3at::encode_command_int(Cmd::enable, 1));
  c.send(p3at::encode_command_int(Cmd::vel, 300));
  for (int i = 0; i < 20; ++i) {  // keep the watchdog fed
    c.advance(100);
    c.send(p3at::encode_command(p3at::kPulse));
  }
  // 1 s ramp at 300 mm/s^2 (0.15 m) then 1 s at 0.3 m/s
  EXPECT_NEAR(c.sim.x_m(), 0.45, 0.01);
  EXPECT_TRUE(c.last_sip().motors_enabled());
  EXPECT_EQ(c.last_sip().type, p3at::kSipMoving);
  c.send(p3at::encode_command_int(Cmd::vel, 0));
  c.send(p3at::encode_command_int(Cmd::rvel, 90));
  for (int i = 0; i < 20; ++i) {
    c.advance(100);
    c.send(p3at::encode_command(p3at::kPulse));
  }
  EXPECT_GT(c.sim.theta_rad(), 1.0);  // CCW
  const p3at::Sip s = c.last_sip();
  EXPECT_GT(s.right_vel, s.left_vel);
}

TEST(SimController, WatchdogStopsTheRobot) {
  Client c;
  c.handshake();
  c.send(p3at::encode_command_int(Cmd::enable, 1));
  c.send(p3at::encode_command_int(Cmd::vel, 200));
  c.advance(1900);
  EXPECT_GT(c.sim.target_v_mps(), 0.1f);
  c.advance(200);
  EXPECT_EQ(c.sim.target_v_mps(), 0.0f);
  EXPECT_EQ(c.sim.counters().watchdog_trips, 1u);
}

TEST(SimController, SetvLimitsAndCloseStops) {
  Client c;
  c.handshake();
  c.send(p3at::encode_command_int(Cmd::setv, 400));
  c.send(p3at::encode_command_int(Cmd::enable, 1));
  c.send(p3at::encode_command_int(Cmd::vel, 2000));
  c.advance(1);
  EXPECT_NEAR(c.sim.target_v_mps(), 0.4f, 1e-6f);
  c.send(p3at::encode_command(p3at::kClose));
  c.advance(1);
  EXPECT_EQ(c.sim.link_state(), SimLinkState::idle);
  EXPECT_FALSE(c.sim.motors_enabled());
  EXPECT_EQ(c.sim.target_v_mps(), 0.0f);
}

TEST(SimController, ConfigPacketAndSonarsAndSeto) {
  Client c;
  c.handshake();
  c.sim.set_sonar_range_mm(3, 777);
  c.send(p3at::encode_command(Cmd::config));
  c.advance(400);
  bool config = false;
  bool saw3 = false;
  for (const auto& g : c.got) {
    config = config || g[0] == p3at::kConfigPacket;
    p3at::Sip s;
    if (p3at::is_standard_sip(g[0]) && p3at::decode_sip(g.data(), g.size(), s) == p3at::SipError::ok) {
      EXPECT_EQ(s.sonar_count, 8);
      for (int i = 0; i < s.sonar_count; ++i)
        if (s.sonars[static_cast<size_t>(i)].index == 3) saw3 = s.sonars[static_cast<size_t>(i)].range == 777;
    }
  }
  EXPECT_TRUE(config);
  EXPECT_TRUE(saw3);
  c.sim.set_pose(1.0, 2.0, 0.5);
  c.send(p3at::encode_command(Cmd::seto));
  EXPECT_EQ(c.sim.x_m(), 0.0);
}

TEST(SimController, MisbehaviourCorruptsDropsAndGarbles) {
  Client c;
  c.handshake();
  c.sim.faults().corrupt_next = 2;
  c.got.clear();
  c.advance(300);
  EXPECT_EQ(c.parser.bad_checksums(), 2u);
  c.sim.faults().garbage_prob = 1.0;
  c.advance(300);
  EXPECT_GT(c.parser.garbage_bytes(), 0u);
  c.sim.faults().garbage_prob = 0.0;
  c.sim.faults().silent = true;
  c.got.clear();
  c.advance(500);
  EXPECT_TRUE(c.got.empty());
  c.sim.faults().silent = false;
  c.sim.faults().drop_next_bytes = 3;
  c.advance(250);
  EXPECT_GE(c.sips(), 1);  // the first SIP lost its head, the next ones arrive
}

TEST(SimController, ExternalKinematicsLeavesThePoseToTheSimulator) {
  Client c;
  c.sim.set_external_kinematics(true);
  c.handshake();
  c.send(p3at::encode_command_int(Cmd::enable, 1));
  c.send(p3at::encode_command_int(Cmd::vel, 250));
  c.send(p3at::encode_command_int(Cmd::rvel, -30));
  c.advance(100);
  EXPECT_NEAR(c.sim.target_v_mps(), 0.25f, 1e-6f);
  EXPECT_NEAR(c.sim.target_w_radps(), -30.0f * static_cast<float>(M_PI) / 180.0f, 1e-5f);
  EXPECT_EQ(c.sim.x_m(), 0.0);
  c.sim.set_pose(3.0, -1.0, 0.0);
  c.advance(200);
  const p3at::Sip s = c.last_sip();
  EXPECT_EQ(s.x, 3000);
  EXPECT_EQ(s.y, static_cast<uint16_t>(0x8000 - 1000));
}

}  // namespace
}  // namespace lrnav::p3at_sim
