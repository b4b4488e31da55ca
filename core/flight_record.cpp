// SPDX-License-Identifier: MIT
#include "core/flight_record.h"

#include <cstring>

namespace lrnav {
namespace {

constexpr std::array<uint32_t, 256> make_crc_table() {
  std::array<uint32_t, 256> t{};
  for (uint32_t i = 0; i < 256; ++i) {
    uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}
constexpr std::array<uint32_t, 256> kCrcTable = make_crc_table();

void put_u32(uint8_t* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}
uint32_t get_u32(const uint8_t* p) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(p[i]) << (8 * i);
  return v;
}
void put_f32(uint8_t* p, float f) {
  uint32_t v;
  std::memcpy(&v, &f, 4);
  put_u32(p, v);
}
float get_f32(const uint8_t* p) {
  const uint32_t v = get_u32(p);
  float f;
  std::memcpy(&f, &v, 4);
  return f;
}

}  // namespace

uint32_t crc32_ieee(const uint8_t* data, int n) {
  uint32_t c = 0xFFFFFFFFu;
  for (int i = 0; i < n; ++i) c = kCrcTable[(c ^ data[i]) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

void encode_flight_record(const FlightRecord& r, FlightBytes& out) {
  out.fill(0);
  uint8_t* p = out.data();
  put_u32(p, kFlightMagic);
  put_u32(p + 4, r.sequence);
  put_u32(p + 8, static_cast<uint32_t>(static_cast<uint64_t>(r.t_us)));
  put_u32(p + 12, static_cast<uint32_t>(static_cast<uint64_t>(r.t_us) >> 32));
  p[16] = static_cast<uint8_t>(r.kind);
  p[17] = r.state;
  p[18] = r.flags;
  uint8_t* q = p + 20;
  switch (r.kind) {
    case FlightKind::tick: {
      const FlightTick& t = r.tick;
      const float f[9] = {t.heading_deg, t.heading_raw_deg, t.distance_m, t.entropy, t.cmd_v_mps,
                          t.cmd_w_dps,   t.odom_x_m,        t.odom_y_m,   t.odom_theta_deg};
      for (int i = 0; i < 9; ++i) put_f32(q + 4 * i, f[i]);
      put_u32(q + 36, t.faults);
      break;
    }
    case FlightKind::task_stats: {
      const FlightTaskStats& s = r.task;
      std::memcpy(q, s.name, sizeof s.name);
      q[sizeof s.name - 1] = 0;
      put_u32(q + 12, s.count);
      put_u32(q + 16, s.overruns);
      put_u32(q + 20, s.skips);
      put_f32(q + 24, s.mean_us);
      put_f32(q + 28, s.max_us);
      put_u32(q + 32, s.reserved);
      break;
    }
    case FlightKind::event: {
      const FlightEvent& e = r.event;
      q[0] = static_cast<uint8_t>(e.code);
      q[1] = static_cast<uint8_t>(e.code >> 8);
      q[2] = static_cast<uint8_t>(e.arg);
      q[3] = static_cast<uint8_t>(e.arg >> 8);
      std::memcpy(q + 4, e.text, sizeof e.text);
      q[4 + sizeof e.text - 1] = 0;
      break;
    }
  }
  put_u32(p + 60, crc32_ieee(p, 60));
}

bool decode_flight_record(const uint8_t* p, int n, FlightRecord& r) {
  if (p == nullptr || n < kFlightRecordSize) return false;
  if (get_u32(p) != kFlightMagic) return false;
  if (get_u32(p + 60) != crc32_ieee(p, 60)) return false;
  const uint8_t kind = p[16];
  if (kind < 1 || kind > 3) return false;
  r = FlightRecord{};
  r.sequence = get_u32(p + 4);
  r.t_us = static_cast<int64_t>(static_cast<uint64_t>(get_u32(p + 8)) | (static_cast<uint64_t>(get_u32(p + 12)) << 32));
  r.kind = static_cast<FlightKind>(kind);
  r.state = p[17];
  r.flags = p[18];
  const uint8_t* q = p + 20;
  switch (r.kind) {
    case FlightKind::tick: {
      FlightTick& t = r.tick;
      float* f[9] = {&t.heading_deg, &t.heading_raw_deg, &t.distance_m, &t.entropy, &t.cmd_v_mps,
                     &t.cmd_w_dps,   &t.odom_x_m,        &t.odom_y_m,   &t.odom_theta_deg};
      for (int i = 0; i < 9; ++i) *f[i] = get_f32(q + 4 * i);
      t.faults = get_u32(q + 36);
      break;
    }
    case FlightKind::task_stats: {
      FlightTaskStats& s = r.task;
      std::memcpy(s.name, q, sizeof s.name);
      s.name[sizeof s.name - 1] = 0;
      s.count = get_u32(q + 12);
      s.overruns = get_u32(q + 16);
      s.skips = get_u32(q + 20);
      s.mean_us = get_f32(q + 24);
      s.max_us = get_f32(q + 28);
      s.reserved = get_u32(q + 32);
      break;
    }
    case FlightKind::event: {
      FlightEvent& e = r.event;
      e.code = static_cast<uint16_t>(q[0] | (q[1] << 8));
      e.arg = static_cast<uint16_t>(q[2] | (q[3] << 8));
      std::memcpy(e.text, q + 4, sizeof e.text);
      e.text[sizeof e.text - 1] = 0;
      break;
    }
  }
  return r.sequence != 0;
}

}  // namespace lrnav
