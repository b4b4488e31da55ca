// SPDX-License-Identifier: MIT
#include "drivers/p3at/sip.h"

#include <cstring>

namespace lrnav::p3at {

const char* sip_error_name(SipError e) {
  switch (e) {
    case SipError::ok: return "ok";
    case SipError::not_a_sip: return "not a standard SIP";
    case SipError::too_short: return "SIP shorter than its fixed fields";
    case SipError::sonar_overrun: return "sonar readings run past the end of the SIP";
    case SipError::too_many_sonars: return "more sonar readings than the decoder holds";
  }
  return "unknown";
}

SipError decode_sip(const uint8_t* p, size_t n, Sip& out) {
  if (n < 1 || !is_standard_sip(p[0])) return SipError::not_a_sip;
  if (n < kSipFixedBytes) return SipError::too_short;
  Sip s;
  s.type = p[0];
  s.x = static_cast<uint16_t>(get_u16(&p[1]) & 0x7FFF);
  s.y = static_cast<uint16_t>(get_u16(&p[3]) & 0x7FFF);
  s.th = get_i16(&p[5]);
  s.left_vel = get_i16(&p[7]);
  s.right_vel = get_i16(&p[9]);
  s.battery_dv = p[11];
  s.stall_left = (p[12] & 0x01) != 0;
  s.rear_bumpers = static_cast<uint8_t>(p[12] >> 1);
  s.stall_right = (p[13] & 0x01) != 0;
  s.front_bumpers = static_cast<uint8_t>(p[13] >> 1);
  s.control = get_i16(&p[14]);
  s.flags = get_u16(&p[16]);
  s.compass = p[18];
  s.sonar_count = p[19];
  if (s.sonar_count > kMaxSipSonars) return SipError::too_many_sonars;
  size_t at = kSipFixedBytes;
  if (at + 3u * s.sonar_count > n) return SipError::sonar_overrun;
  for (size_t i = 0; i < s.sonar_count; ++i, at += 3) {
    s.sonars[i].index = p[at];
    s.sonars[i].range = get_u16(&p[at + 1]);
  }
  if (at + 5 <= n) {
    s.has_io = true;
    s.analog = p[at + 2];
    s.digin = p[at + 3];
    s.digout = p[at + 4];
    at += 5;
    if (at + 2 <= n) {
      s.has_battery_x10 = true;
      s.battery_x10 = get_u16(&p[at]);
    }
  }
  out = s;
  return SipError::ok;
}

size_t encode_sip(const Sip& s, uint8_t* out) {
  const size_t sonars = s.sonar_count;
  if (sonars > kMaxSipSonars) return 0;
  size_t n = kSipFixedBytes + 3 * sonars + (s.has_io ? 5 : 0) + (s.has_io && s.has_battery_x10 ? 2 : 0);
  if (n > kMaxPayload) return 0;
  out[0] = s.type;
  put_u16(&out[1], static_cast<uint16_t>(s.x & 0x7FFF));
  put_u16(&out[3], static_cast<uint16_t>(s.y & 0x7FFF));
  put_u16(&out[5], static_cast<uint16_t>(s.th));
  put_u16(&out[7], static_cast<uint16_t>(s.left_vel));
  put_u16(&out[9], static_cast<uint16_t>(s.right_vel));
  out[11] = s.battery_dv;
  out[12] = static_cast<uint8_t>((s.stall_left ? 1 : 0) | (s.rear_bumpers << 1));
  out[13] = static_cast<uint8_t>((s.stall_right ? 1 : 0) | (s.front_bumpers << 1));
  put_u16(&out[14], static_cast<uint16_t>(s.control));
  put_u16(&out[16], s.flags);
  out[18] = s.compass;
  out[19] = static_cast<uint8_t>(sonars);
  size_t at = kSipFixedBytes;
  for (size_t i = 0; i < sonars; ++i, at += 3) {
    out[at] = s.sonars[i].index;
    put_u16(&out[at + 1], s.sonars[i].range);
  }
  if (s.has_io) {
    out[at] = 0;
    out[at + 1] = 0;
    out[at + 2] = s.analog;
    out[at + 3] = s.digin;
    out[at + 4] = s.digout;
    at += 5;
    if (s.has_battery_x10) {
      put_u16(&out[at], s.battery_x10);
      at += 2;
    }
  }
  return at;
}

namespace {
size_t copy_cstring(const uint8_t* p, size_t n, size_t at, std::array<char, kRobotStringMax>& dst) {
  size_t k = 0;
  while (at < n && p[at] != 0) {
    if (k + 1 < dst.size()) dst[k++] = static_cast<char>(p[at]);
    ++at;
  }
  dst[k] = '\0';
  return at < n ? at + 1 : n;  // past the terminator
}
}  // namespace

void decode_sync2(const uint8_t* p, size_t n, RobotId& out) {
  out = RobotId{};
  if (n < 1) return;
  size_t at = 1;
  at = copy_cstring(p, n, at, out.name);
  at = copy_cstring(p, n, at, out.robot_class);
  copy_cstring(p, n, at, out.subclass);
}

size_t encode_sync2(const char* name, const char* robot_class, const char* subclass, uint8_t* out) {
  const size_t a = std::strlen(name), b = std::strlen(robot_class), c = std::strlen(subclass);
  const size_t n = 1 + a + 1 + b + 1 + c + 1;
  if (n > kMaxPayload) return 0;
  out[0] = static_cast<uint8_t>(Cmd::sync2);
  size_t at = 1;
  std::memcpy(&out[at], name, a + 1);
  at += a + 1;
  std::memcpy(&out[at], robot_class, b + 1);
  at += b + 1;
  std::memcpy(&out[at], subclass, c + 1);
  return n;
}

}  // namespace lrnav::p3at
