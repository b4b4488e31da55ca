// SPDX-License-Identifier: MIT
// The standard server information packet (SIP, types 0x32 stopped / 0x33 moving) and the
// SYNC2 reply: decoding for the driver and encoding for the simulated controller. Pure.
//
// SIP payload layout (little-endian integers), after the type byte:
//   x u16 (15-bit wrapping counter), y u16 (15 bits), th i16 (4096 per turn, CCW),
//   left vel i16 mm/s, right vel i16 mm/s, battery u8 (decivolts),
//   stall/bumper L u8 (bit 0 left wheel stall, bits 1-7 rear bumpers),
//   stall/bumper R u8 (bit 0 right wheel stall, bits 1-7 front bumpers),
//   control i16 (heading setpoint), flags u16 (bit 0 motors enabled), compass u8 (2 deg),
//   sonar count u8, then count x {index u8, range u16 (mm)},
//   optional: grip u8, anport u8, analog u8, digin u8, digout u8, battery x10 u16, ...
// (Layout as documented by the Pioneer operations manual; AriaCoda's ArRobot and ROS p2os
// read the same fields.)
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "drivers/p3at/protocol.h"

namespace lrnav::p3at {

inline constexpr size_t kMaxSipSonars = 32;
inline constexpr size_t kSipFixedBytes = 20;  // type .. sonar count

struct SonarEntry {
  uint8_t index = 0;
  uint16_t range = 0;  // mm
};

struct Sip {
  uint8_t type = kSipStopped;
  uint16_t x = 0;  // raw 15-bit counters, distance units
  uint16_t y = 0;
  int16_t th = 0;  // 4096 per turn
  int16_t left_vel = 0;  // mm/s
  int16_t right_vel = 0;
  uint8_t battery_dv = 0;
  bool stall_left = false;
  bool stall_right = false;
  uint8_t rear_bumpers = 0;   // 7 bits
  uint8_t front_bumpers = 0;  // 7 bits
  int16_t control = 0;
  uint16_t flags = 0;
  uint8_t compass = 0;
  uint8_t sonar_count = 0;
  std::array<SonarEntry, kMaxSipSonars> sonars{};
  bool has_io = false;  // the 5 optional I/O bytes were present
  uint8_t digin = 0, digout = 0, analog = 0;
  bool has_battery_x10 = false;
  uint16_t battery_x10 = 0;  // decivolts with more range (newer firmware)

  bool motors_enabled() const { return (flags & 0x01) != 0; }
  float battery_v() const {
    return has_battery_x10 ? static_cast<float>(battery_x10) / 10.0f : static_cast<float>(battery_dv) / 10.0f;
  }
};

enum class SipError : uint8_t { ok, not_a_sip, too_short, sonar_overrun, too_many_sonars };
const char* sip_error_name(SipError e);

// Decodes a checksum-verified payload (payload[0] is the type byte).
SipError decode_sip(const uint8_t* payload, size_t n, Sip& out);

// Encodes a SIP payload into out (capacity kMaxPayload); returns its size, 0 if it does not fit.
size_t encode_sip(const Sip& sip, uint8_t* out);

// SYNC2 reply: 02 name\0 class\0 subclass\0.
inline constexpr size_t kRobotStringMax = 32;
struct RobotId {
  std::array<char, kRobotStringMax> name{};
  std::array<char, kRobotStringMax> robot_class{};
  std::array<char, kRobotStringMax> subclass{};
};
// Missing strings stay empty; over-long ones are truncated.
void decode_sync2(const uint8_t* payload, size_t n, RobotId& out);
size_t encode_sync2(const char* name, const char* robot_class, const char* subclass, uint8_t* out);

}  // namespace lrnav::p3at
