// SPDX-License-Identifier: MIT
#include "drivers/can/canopen.h"

#include <cstddef>

namespace lrnav::can {

namespace {
void put16(uint8_t* p, uint16_t v) {
  p[0] = static_cast<uint8_t>(v);
  p[1] = static_cast<uint8_t>(v >> 8);
}
void put32(uint8_t* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}
uint16_t get16(const uint8_t* p) { return static_cast<uint16_t>(p[0] | (p[1] << 8)); }
uint32_t get32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | (static_cast<uint32_t>(p[1]) << 8) | (static_cast<uint32_t>(p[2]) << 16) |
         (static_cast<uint32_t>(p[3]) << 24);
}
CanFrame frame(uint32_t id, uint8_t len) {
  CanFrame f;
  f.id = id;
  f.len = len;
  return f;
}
}  // namespace

const char* drive_state_name(DriveState s) {
  switch (s) {
    case DriveState::not_ready: return "not ready to switch on";
    case DriveState::switch_on_disabled: return "switch on disabled";
    case DriveState::ready_to_switch_on: return "ready to switch on";
    case DriveState::switched_on: return "switched on";
    case DriveState::operation_enabled: return "operation enabled";
    case DriveState::quick_stop_active: return "quick stop active";
    case DriveState::fault_reaction_active: return "fault reaction active";
    case DriveState::fault: return "fault";
    case DriveState::unknown: return "unknown";
  }
  return "unknown";
}

DriveState decode_statusword(uint16_t sw) {
  const uint16_t a = sw & 0x4F, b = sw & 0x6F;
  if (a == 0x00) return DriveState::not_ready;
  if (a == 0x40) return DriveState::switch_on_disabled;
  if (b == 0x21) return DriveState::ready_to_switch_on;
  if (b == 0x23) return DriveState::switched_on;
  if (b == 0x27) return DriveState::operation_enabled;
  if (b == 0x07) return DriveState::quick_stop_active;
  if (a == 0x0F) return DriveState::fault_reaction_active;
  if (a == 0x08) return DriveState::fault;
  return DriveState::unknown;
}

uint16_t encode_statusword(DriveState s) {
  switch (s) {
    case DriveState::not_ready: return 0x0000;
    case DriveState::switch_on_disabled: return 0x0240;
    case DriveState::ready_to_switch_on: return 0x0221;
    case DriveState::switched_on: return 0x0223;
    case DriveState::operation_enabled: return 0x0227;
    case DriveState::quick_stop_active: return 0x0207;
    case DriveState::fault_reaction_active: return 0x020F;
    case DriveState::fault: return 0x0208;
    case DriveState::unknown: return 0x00FF;
  }
  return 0;
}

CanFrame nmt(NmtCommand cmd, uint8_t node) {
  CanFrame f = frame(kNmtId, 2);
  f.data[0] = static_cast<uint8_t>(cmd);
  f.data[1] = node;
  return f;
}

CanFrame heartbeat(uint8_t node, NmtState s) {
  CanFrame f = frame(kHeartbeatBase + node, 1);
  f.data[0] = static_cast<uint8_t>(s);
  return f;
}

CanFrame sdo_download(uint8_t node, uint16_t index, uint8_t sub, uint32_t value, uint8_t size) {
  CanFrame f = frame(kSdoRxBase + node, 8);
  if (size < 1 || size > 4) size = 4;
  f.data[0] = static_cast<uint8_t>(0x20 | ((4 - size) << 2) | 0x03);  // expedited, size indicated
  put16(&f.data[1], index);
  f.data[3] = sub;
  put32(&f.data[4], value);
  for (int i = 4 + size; i < 8; ++i) f.data[static_cast<size_t>(i)] = 0;
  return f;
}

bool decode_sdo_download(const CanFrame& f, SdoRequest& out) {
  if (f.len != 8 || (f.data[0] & 0xE3) != 0x23) return false;
  out.size = static_cast<uint8_t>(4 - ((f.data[0] >> 2) & 0x03));
  out.index = get16(&f.data[1]);
  out.sub = f.data[3];
  out.value = get32(&f.data[4]);
  if (out.size < 4) out.value &= (1u << (8 * out.size)) - 1u;
  return true;
}

CanFrame sdo_download_ok(uint8_t node, uint16_t index, uint8_t sub) {
  CanFrame f = frame(kSdoTxBase + node, 8);
  f.data[0] = 0x60;
  put16(&f.data[1], index);
  f.data[3] = sub;
  return f;
}

CanFrame sdo_abort(uint8_t node, uint16_t index, uint8_t sub, uint32_t code) {
  CanFrame f = frame(kSdoTxBase + node, 8);
  f.data[0] = 0x80;
  put16(&f.data[1], index);
  f.data[3] = sub;
  put32(&f.data[4], code);
  return f;
}

SdoReply decode_sdo_reply(const CanFrame& f, uint16_t& index, uint8_t& sub, uint32_t& abort_code) {
  if (f.len != 8) return SdoReply::other;
  index = get16(&f.data[1]);
  sub = f.data[3];
  if (f.data[0] == 0x60) return SdoReply::ok;
  if (f.data[0] == 0x80) {
    abort_code = get32(&f.data[4]);
    return SdoReply::abort;
  }
  return SdoReply::other;
}

CanFrame rpdo1(uint8_t node, uint16_t controlword, int32_t target_velocity) {
  CanFrame f = frame(kRpdo1Base + node, 6);
  put16(&f.data[0], controlword);
  put32(&f.data[2], static_cast<uint32_t>(target_velocity));
  return f;
}

bool decode_rpdo1(const CanFrame& f, uint16_t& controlword, int32_t& target_velocity) {
  if (f.len != 6) return false;
  controlword = get16(&f.data[0]);
  target_velocity = static_cast<int32_t>(get32(&f.data[2]));
  return true;
}

CanFrame tpdo1(uint8_t node, uint16_t statusword, int32_t velocity_actual) {
  CanFrame f = frame(kTpdo1Base + node, 6);
  put16(&f.data[0], statusword);
  put32(&f.data[2], static_cast<uint32_t>(velocity_actual));
  return f;
}

bool decode_tpdo1(const CanFrame& f, uint16_t& statusword, int32_t& velocity_actual) {
  if (f.len != 6) return false;
  statusword = get16(&f.data[0]);
  velocity_actual = static_cast<int32_t>(get32(&f.data[2]));
  return true;
}

CanFrame emcy(uint8_t node, uint16_t error_code, uint8_t error_register) {
  CanFrame f = frame(kEmcyBase + node, 8);
  put16(&f.data[0], error_code);
  f.data[2] = error_register;
  return f;
}

void config_sequence(uint8_t node, uint16_t heartbeat_ms, uint16_t tpdo_event_ms, SdoWrite (&out)[kConfigWrites]) {
  const uint32_t rpdo = kRpdo1Base + node, tpdo = kTpdo1Base + node, off = 0x80000000u;
  const SdoWrite seq[kConfigWrites] = {
      {kModesOfOperation, 0, static_cast<uint32_t>(kProfileVelocityMode), 1},
      {kProducerHeartbeat, 0, heartbeat_ms, 2},
      {0x1400, 1, off | rpdo, 4},  // RPDO1 off while remapped
      {0x1600, 0, 0, 1},
      {0x1600, 1, 0x60400010u, 4},  // controlword, 16 bits
      {0x1600, 2, 0x60FF0020u, 4},  // target velocity, 32 bits
      {0x1600, 0, 2, 1},
      {0x1400, 2, 0xFF, 1},         // asynchronous: acted on at once
      {0x1400, 1, rpdo, 4},
      {0x1800, 1, off | tpdo, 4},   // TPDO1 off while remapped
      {0x1A00, 0, 0, 1},
      {0x1A00, 1, 0x60410010u, 4},  // statusword, 16 bits
      {0x1A00, 2, 0x606C0020u, 4},  // velocity actual, 32 bits
      {0x1A00, 0, 2, 1},
      {0x1800, 2, 0xFF, 1},         // event-driven ...
      {0x1800, 5, tpdo_event_ms, 2},  // ... with an event timer
      {0x1800, 1, tpdo, 4},
  };
  for (int i = 0; i < kConfigWrites; ++i) out[i] = seq[i];
}

}  // namespace lrnav::can
