// SPDX-License-Identifier: MIT
// The Pioneer client-server packet format (issue 6): framing, checksum, command encoding and
// a resynchronising packet parser. Pure: no OS calls, no heap, fixed buffers.
//
//   FA FB <len> <payload: type/command byte, arguments> <checksum hi> <checksum lo>
//   len counts payload + 2 checksum bytes; payload is at most 200 bytes.
//   Checksum: successive payload byte pairs added as big-endian 16-bit words (mod 2^16);
//   an odd last byte is XORed into the low byte. Data integers are little-endian.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace lrnav::p3at {

inline constexpr uint8_t kHeader0 = 0xFA;
inline constexpr uint8_t kHeader1 = 0xFB;
inline constexpr size_t kMaxPayload = 200;
inline constexpr size_t kMaxPacket = 3 + kMaxPayload + 2;  // header, length, payload, checksum
static_assert(kMaxPayload + 2 <= 255, "the length byte must hold payload + checksum");

// Client command numbers (ArCommands in ARIA's naming; values from the protocol manual).
enum class Cmd : uint8_t {
  sync0 = 0,      // also PULSE once connected
  sync1 = 1,      // also OPEN
  sync2 = 2,      // also CLOSE
  enable = 4,     // int: 1 motors on, 0 off
  seta = 5,       // int: translational acceleration mm/s^2
  setv = 6,       // int: max translational velocity mm/s
  seto = 7,       // reset odometry to 0,0,0
  setrv = 10,     // int: max rotational velocity deg/s
  vel = 11,       // int: translational velocity mm/s
  config = 18,    // request a configuration packet (0x20)
  rvel = 21,      // int: rotational velocity deg/s, CCW positive
  stop = 29,
  vel2 = 32,      // int: high byte left, low byte right wheel, signed, units of Vel2Divisor mm/s
  hostbaud = 50,  // int: 0=9600 1=19200 2=38400 3=57600 4=115200
  estop = 55,
};
inline constexpr Cmd kPulse = Cmd::sync0;
inline constexpr Cmd kOpen = Cmd::sync1;
inline constexpr Cmd kClose = Cmd::sync2;

// Argument type bytes.
inline constexpr uint8_t kArgInt = 0x3B;     // positive 16-bit integer follows, LSB first
inline constexpr uint8_t kArgNegInt = 0x1B;  // magnitude of a negative integer follows
inline constexpr uint8_t kArgString = 0x2B;  // length byte and string follow

// Server packet types.
inline constexpr uint8_t kSipStopped = 0x32;
inline constexpr uint8_t kSipMoving = 0x33;
inline constexpr uint8_t kConfigPacket = 0x20;
inline bool is_standard_sip(uint8_t type) { return type == kSipStopped || type == kSipMoving; }

uint16_t checksum(const uint8_t* payload, size_t n);

// An encoded packet, ready to write.
struct Packet {
  std::array<uint8_t, kMaxPacket> bytes{};
  uint8_t size = 0;  // 0 = encoding failed (payload too long)
  const uint8_t* data() const { return bytes.data(); }
};

// Frames an arbitrary payload (server packets, commands).
Packet encode_payload(const uint8_t* payload, size_t n);
// A command without argument: FA FB 03 <cmd> <chk>.
Packet encode_command(Cmd cmd);
// A command with an integer argument; the value is clamped to [-32767, 32767].
Packet encode_command_int(Cmd cmd, int value);
// A command with a string argument (at most kMaxPayload - 3 characters).
Packet encode_command_string(Cmd cmd, const char* s);

// Decodes a client command payload (server side, the simulator): command byte, optional int.
struct DecodedCommand {
  uint8_t cmd = 0;
  bool has_int = false;
  int value = 0;
  bool has_string = false;
};
bool decode_command(const uint8_t* payload, size_t n, DecodedCommand& out);

// Little-endian helpers.
inline uint16_t get_u16(const uint8_t* p) { return static_cast<uint16_t>(p[0] | (p[1] << 8)); }
inline int16_t get_i16(const uint8_t* p) { return static_cast<int16_t>(get_u16(p)); }
inline void put_u16(uint8_t* p, uint16_t v) {
  p[0] = static_cast<uint8_t>(v & 0xFF);
  p[1] = static_cast<uint8_t>(v >> 8);
}

// Byte-stream parser. Bytes go in with push(); next() returns complete, checksum-verified
// payloads one at a time. Anything that is not a valid packet is skipped one byte at a time
// and scanned again, so a real header hidden inside garbage or inside a corrupted packet is
// found (resynchronisation). Bytes that do not fit the buffer drop the oldest.
class PacketParser {
 public:
  static constexpr size_t kBuffer = 2 * kMaxPacket + 64;

  enum class Result : uint8_t { packet, need_more };

  // Appends n bytes; returns how many bytes were discarded because the buffer was full.
  size_t push(const uint8_t* data, size_t n);
  // On Result::packet, payload()/payload_size() describe the packet until the next call.
  Result next();
  const uint8_t* payload() const { return packet_.data(); }
  size_t payload_size() const { return packet_size_; }
  void reset() { n_ = 0; }

  // Counters since construction.
  uint32_t packets() const { return packets_; }
  uint32_t bad_checksums() const { return bad_checksums_; }
  uint32_t bad_lengths() const { return bad_lengths_; }
  uint32_t garbage_bytes() const { return garbage_bytes_; }
  // Times the parser lost framing (bad checksum, bad length, or bytes between packets).
  uint32_t resyncs() const { return resyncs_; }

 private:
  void drop_front(size_t k);
  std::array<uint8_t, kBuffer> buf_{};
  size_t n_ = 0;
  std::array<uint8_t, kMaxPayload> packet_{};
  size_t packet_size_ = 0;
  bool in_garbage_ = false;
  uint32_t packets_ = 0, bad_checksums_ = 0, bad_lengths_ = 0, garbage_bytes_ = 0, resyncs_ = 0;
};

}  // namespace lrnav::p3at
