// SPDX-License-Identifier: MIT
// CANopen (CiA 301) frames used by the CiA 402 base: NMT, heartbeat, expedited SDO
// download, the two PDOs and EMCY, and the CiA 402 drive state from the statusword.
// Pure encoding/decoding; no OS, no heap. See docs/hardware-base.md for the object mapping.
#pragma once

#include <cstdint>

#include "drivers/can/can_frame.h"

namespace lrnav::can {

// COB-ID function codes (pre-defined connection set).
inline constexpr uint32_t kNmtId = 0x000;
inline constexpr uint32_t kEmcyBase = 0x080;
inline constexpr uint32_t kTpdo1Base = 0x180;
inline constexpr uint32_t kRpdo1Base = 0x200;
inline constexpr uint32_t kSdoTxBase = 0x580;  // server -> client (responses)
inline constexpr uint32_t kSdoRxBase = 0x600;  // client -> server (requests)
inline constexpr uint32_t kHeartbeatBase = 0x700;

enum class NmtCommand : uint8_t { start = 0x01, stop = 0x02, pre_operational = 0x80, reset_node = 0x81, reset_comm = 0x82 };
enum class NmtState : uint8_t { boot_up = 0x00, stopped = 0x04, operational = 0x05, pre_operational = 0x7F };

// CiA 402 objects.
inline constexpr uint16_t kControlword = 0x6040;
inline constexpr uint16_t kStatusword = 0x6041;
inline constexpr uint16_t kModesOfOperation = 0x6060;
inline constexpr uint16_t kVelocityActual = 0x606C;
inline constexpr uint16_t kTargetVelocity = 0x60FF;
inline constexpr uint16_t kProducerHeartbeat = 0x1017;
inline constexpr int8_t kProfileVelocityMode = 3;

// Controlword commands (CiA 402 device control).
inline constexpr uint16_t kCwDisableVoltage = 0x0000;
inline constexpr uint16_t kCwQuickStop = 0x0002;
inline constexpr uint16_t kCwShutdown = 0x0006;
inline constexpr uint16_t kCwSwitchOn = 0x0007;
inline constexpr uint16_t kCwEnableOperation = 0x000F;
inline constexpr uint16_t kCwFaultReset = 0x0080;

enum class DriveState : uint8_t {
  not_ready,
  switch_on_disabled,
  ready_to_switch_on,
  switched_on,
  operation_enabled,
  quick_stop_active,
  fault_reaction_active,
  fault,
  unknown,
};
const char* drive_state_name(DriveState s);
DriveState decode_statusword(uint16_t sw);
// A statusword that decodes to s (for the simulated drive).
uint16_t encode_statusword(DriveState s);

CanFrame nmt(NmtCommand cmd, uint8_t node);  // node 0 = all
CanFrame heartbeat(uint8_t node, NmtState s);

// Expedited SDO download (write) of 1, 2 or 4 bytes.
CanFrame sdo_download(uint8_t node, uint16_t index, uint8_t sub, uint32_t value, uint8_t size);
// Server side of it: decodes a request; false if it is not an expedited download.
struct SdoRequest {
  uint16_t index = 0;
  uint8_t sub = 0;
  uint8_t size = 0;
  uint32_t value = 0;
};
bool decode_sdo_download(const CanFrame& f, SdoRequest& out);
CanFrame sdo_download_ok(uint8_t node, uint16_t index, uint8_t sub);
CanFrame sdo_abort(uint8_t node, uint16_t index, uint8_t sub, uint32_t code);
enum class SdoReply : uint8_t { ok, abort, other };
// Decodes a server reply; index/sub/abort code out.
SdoReply decode_sdo_reply(const CanFrame& f, uint16_t& index, uint8_t& sub, uint32_t& abort_code);

// RPDO1: controlword u16 + target velocity i32 (little-endian).
CanFrame rpdo1(uint8_t node, uint16_t controlword, int32_t target_velocity);
bool decode_rpdo1(const CanFrame& f, uint16_t& controlword, int32_t& target_velocity);
// TPDO1: statusword u16 + velocity actual i32.
CanFrame tpdo1(uint8_t node, uint16_t statusword, int32_t velocity_actual);
bool decode_tpdo1(const CanFrame& f, uint16_t& statusword, int32_t& velocity_actual);
CanFrame emcy(uint8_t node, uint16_t error_code, uint8_t error_register);

// Node id of a frame with a per-node COB-ID (id = base + node), 0 if none.
inline uint8_t node_of(const CanFrame& f, uint32_t base) {
  return f.id > base && f.id <= base + 0x7F ? static_cast<uint8_t>(f.id - base) : 0;
}

// One SDO write of the configuration sequence.
struct SdoWrite {
  uint16_t index;
  uint8_t sub;
  uint32_t value;
  uint8_t size;
};
inline constexpr int kConfigWrites = 17;
// The writes that put a drive into profile velocity mode with the PDO mapping above and a
// heartbeat, in order (PDOs are disabled while their mapping is rewritten).
void config_sequence(uint8_t node, uint16_t heartbeat_ms, uint16_t tpdo_event_ms, SdoWrite (&out)[kConfigWrites]);

}  // namespace lrnav::can
