// SPDX-License-Identifier: MIT
// SIP decoding against hand-built packets (field by field, sonar count/index/range), the
// encoder's round trip, and the SYNC2 strings.
#include <gtest/gtest.h>

#include <vector>

#include "drivers/p3at/sip.h"

namespace lrnav::p3at {
namespace {

// A hand-built SIP: every field written byte by byte as the manual lays it out.
std::vector<uint8_t> hand_sip() {
  return {
      0x33,                    // moving
      0x34, 0x92,              // x = 0x1234 with the 16th bit set (must be masked): 0x1234
      0xFF, 0x7F,              // y = 0x7FFF (-1 as signed 15-bit)
      0x00, 0x04,              // th = 1024 (quarter turn)
      0x2C, 0x01,              // left vel 300
      0xD4, 0xFE,              // right vel -300
      0x7B,                    // battery 12.3 V
      0x05,                    // left stall + rear bumper bit 1
      0x03,                    // right stall + front bumper bit 0
      0x10, 0x00,              // control
      0x01, 0x00,              // flags: motors enabled
      0x2D,                    // compass
      0x03,                    // 3 sonar readings
      0x00, 0xF4, 0x01,        // sonar 0: 500 mm
      0x07, 0x88, 0x13,        // sonar 7: 5000 mm
      0x0F, 0x2A, 0x00,        // sonar 15: 42 mm
      0x00, 0x00, 0x80, 0x01, 0x02,  // grip, anport, analog, digin, digout
      0x7C, 0x00,              // battery x10 = 12.4 V
  };
}

TEST(Sip, DecodesHandBuiltPacket) {
  const auto b = hand_sip();
  Sip s;
  ASSERT_EQ(decode_sip(b.data(), b.size(), s), SipError::ok);
  EXPECT_EQ(s.type, 0x33);
  EXPECT_EQ(s.x, 0x1234);
  EXPECT_EQ(s.y, 0x7FFF);
  EXPECT_EQ(s.th, 1024);
  EXPECT_EQ(s.left_vel, 300);
  EXPECT_EQ(s.right_vel, -300);
  EXPECT_EQ(s.battery_dv, 123);
  EXPECT_TRUE(s.stall_left);
  EXPECT_TRUE(s.stall_right);
  EXPECT_EQ(s.rear_bumpers, 0x02);
  EXPECT_EQ(s.front_bumpers, 0x01);
  EXPECT_EQ(s.control, 16);
  EXPECT_TRUE(s.motors_enabled());
  EXPECT_EQ(s.compass, 0x2D);
  ASSERT_EQ(s.sonar_count, 3);
  EXPECT_EQ(s.sonars[0].index, 0);
  EXPECT_EQ(s.sonars[0].range, 500);
  EXPECT_EQ(s.sonars[1].index, 7);
  EXPECT_EQ(s.sonars[1].range, 5000);
  EXPECT_EQ(s.sonars[2].index, 15);
  EXPECT_EQ(s.sonars[2].range, 42);
  EXPECT_TRUE(s.has_io);
  EXPECT_EQ(s.analog, 0x80);
  EXPECT_EQ(s.digin, 1);
  EXPECT_EQ(s.digout, 2);
  EXPECT_TRUE(s.has_battery_x10);
  EXPECT_FLOAT_EQ(s.battery_v(), 12.4f);
}

TEST(Sip, WithoutOptionalTailUsesBatteryByte) {
  auto b = hand_sip();
  b.resize(kSipFixedBytes + 9);  // up to the sonars
  Sip s;
  ASSERT_EQ(decode_sip(b.data(), b.size(), s), SipError::ok);
  EXPECT_FALSE(s.has_io);
  EXPECT_FLOAT_EQ(s.battery_v(), 12.3f);
}

TEST(Sip, RejectsMalformed) {
  auto b = hand_sip();
  Sip s;
  EXPECT_EQ(decode_sip(b.data(), 10, s), SipError::too_short);
  b[19] = 9;  // claims 9 sonar readings: runs past the end
  EXPECT_EQ(decode_sip(b.data(), kSipFixedBytes + 9, s), SipError::sonar_overrun);
  b[19] = 200;
  EXPECT_EQ(decode_sip(b.data(), b.size(), s), SipError::too_many_sonars);
  b[0] = 0x20;
  EXPECT_EQ(decode_sip(b.data(), b.size(), s), SipError::not_a_sip);
  EXPECT_EQ(decode_sip(b.data(), 0, s), SipError::not_a_sip);
}

TEST(Sip, EncodeDecodeRoundTrip) {
  Sip s;
  s.type = kSipStopped;
  s.x = 32767;
  s.y = 1;
  s.th = -2048;
  s.left_vel = -5;
  s.right_vel = 7;
  s.battery_dv = 130;
  s.rear_bumpers = 0x7F;
  s.flags = 0x0101;
  s.sonar_count = 16;
  for (int i = 0; i < 16; ++i) s.sonars[static_cast<size_t>(i)] = {static_cast<uint8_t>(i), static_cast<uint16_t>(100 * i)};
  s.has_io = true;
  s.has_battery_x10 = true;
  s.battery_x10 = 131;
  uint8_t buf[kMaxPayload];
  const size_t n = encode_sip(s, buf);
  ASSERT_GT(n, 0u);
  Sip d;
  ASSERT_EQ(decode_sip(buf, n, d), SipError::ok);
  EXPECT_EQ(d.x, s.x);
  EXPECT_EQ(d.th, s.th);
  EXPECT_EQ(d.rear_bumpers, 0x7F);
  EXPECT_EQ(d.sonar_count, 16);
  EXPECT_EQ(d.sonars[15].range, 1500);
  EXPECT_EQ(d.battery_x10, 131);
}

TEST(Sync2, DecodesNameClassSubclass) {
  uint8_t buf[kMaxPayload];
  const size_t n = encode_sync2("Robbie", "Pioneer", "p3at", buf);
  RobotId id;
  decode_sync2(buf, n, id);
  EXPECT_STREQ(id.name.data(), "Robbie");
  EXPECT_STREQ(id.robot_class.data(), "Pioneer");
  EXPECT_STREQ(id.subclass.data(), "p3at");
  // Missing terminators and strings: whatever is there, nothing past the end.
  const uint8_t partial[] = {0x02, 'A', 'B'};
  decode_sync2(partial, sizeof partial, id);
  EXPECT_STREQ(id.name.data(), "AB");
  EXPECT_STREQ(id.subclass.data(), "");
  std::vector<uint8_t> longname(100, 'x');
  longname[0] = 0x02;
  decode_sync2(longname.data(), longname.size(), id);
  EXPECT_EQ(std::string(id.name.data()).size(), kRobotStringMax - 1);
}

}  // namespace
}  // namespace lrnav::p3at
