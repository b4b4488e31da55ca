// SPDX-License-Identifier: MIT
// The flight recorder's record: one fixed-size, self-checking binary record per control
// tick (and one per task every few seconds for the scheduler statistics). The file format
// is documented in docs/reliability.md; encoding and decoding are pure so they can be
// tested and fuzzed without a file.
//
// Record layout (64 bytes, little-endian):
//   0  u32 magic 'LRFR'        4  u32 sequence (monotonic from 1)   8  i64 t_us
//   16 u8 kind  17 u8 state  18 u8 flags  19 u8 reserved
//   20..59: kind-specific payload (10 x 4 bytes)
//   60 u32 CRC-32 (IEEE) of bytes 0..59
#pragma once

#include <array>
#include <cstdint>

namespace lrnav {

inline constexpr uint32_t kFlightMagic = 0x5246524Cu;  // "LRFR" little-endian
inline constexpr int kFlightRecordSize = 64;

enum class FlightKind : uint8_t { tick = 1, task_stats = 2, event = 3 };

// Bits of FlightRecord::flags for tick records.
enum FlightFlag : uint8_t {
  kFlightFrameValid = 1u << 0,
  kFlightGated = 1u << 1,
  kFlightHeadingValid = 1u << 2,
  kFlightDistanceValid = 1u << 3,
  kFlightMotorsEnabled = 1u << 4,
  kFlightProtectiveStop = 1u << 5,
  kFlightCollision = 1u << 6,
};

struct FlightTick {
  float heading_deg = 0, heading_raw_deg = 0, distance_m = 0, entropy = 0;
  float cmd_v_mps = 0, cmd_w_dps = 0;
  float odom_x_m = 0, odom_y_m = 0, odom_theta_deg = 0;
  uint32_t faults = 0;  // bit mask of active faults (firmware-defined)
};

struct FlightTaskStats {
  char name[12] = {};
  uint32_t count = 0, overruns = 0, skips = 0;
  float mean_us = 0, max_us = 0;
  uint32_t reserved = 0;
};

struct FlightEvent {
  uint16_t code = 0;       // firmware-defined event code (transition reason, fault)
  uint16_t arg = 0;
  char text[36] = {};      // short NUL-terminated description
};

struct FlightRecord {
  uint32_t sequence = 0;
  int64_t t_us = 0;
  FlightKind kind = FlightKind::tick;
  uint8_t state = 0;
  uint8_t flags = 0;
  FlightTick tick{};
  FlightTaskStats task{};
  FlightEvent event{};
};

using FlightBytes = std::array<uint8_t, kFlightRecordSize>;

uint32_t crc32_ieee(const uint8_t* data, int n);
void encode_flight_record(const FlightRecord& r, FlightBytes& out);
// False when the bytes are not a complete, intact record (wrong magic, CRC or kind).
bool decode_flight_record(const uint8_t* bytes, int n, FlightRecord& out);

}  // namespace lrnav
