// SPDX-License-Identifier: MIT
#include "drivers/p3at/protocol.h"

#include <cstring>

namespace lrnav::p3at {

uint16_t checksum(const uint8_t* payload, size_t n) {
  uint32_t c = 0;
  size_t i = 0;
  for (; i + 1 < n; i += 2) {
    c += static_cast<uint32_t>((payload[i] << 8) | payload[i + 1]);
    c &= 0xFFFF;
  }
  if (i < n) c ^= payload[i];
  return static_cast<uint16_t>(c);
}

Packet encode_payload(const uint8_t* payload, size_t n) {
  Packet p;
  if (n == 0 || n > kMaxPayload) return p;
  p.bytes[0] = kHeader0;
  p.bytes[1] = kHeader1;
  p.bytes[2] = static_cast<uint8_t>(n + 2);
  std::memcpy(&p.bytes[3], payload, n);
  const uint16_t c = checksum(payload, n);
  p.bytes[3 + n] = static_cast<uint8_t>(c >> 8);
  p.bytes[4 + n] = static_cast<uint8_t>(c & 0xFF);
  p.size = static_cast<uint8_t>(n + 5);
  return p;
}

Packet encode_command(Cmd cmd) {
  const uint8_t b = static_cast<uint8_t>(cmd);
  return encode_payload(&b, 1);
}

Packet encode_command_int(Cmd cmd, int value) {
  if (value > 32767) value = 32767;
  if (value < -32767) value = -32767;
  const uint16_t mag = static_cast<uint16_t>(value < 0 ? -value : value);
  uint8_t b[4] = {static_cast<uint8_t>(cmd), value < 0 ? kArgNegInt : kArgInt, 0, 0};
  put_u16(&b[2], mag);
  return encode_payload(b, sizeof b);
}

Packet encode_command_string(Cmd cmd, const char* s) {
  std::array<uint8_t, kMaxPayload> b{};
  const size_t len = std::strlen(s);
  if (len > kMaxPayload - 3) return Packet{};
  b[0] = static_cast<uint8_t>(cmd);
  b[1] = kArgString;
  b[2] = static_cast<uint8_t>(len);
  std::memcpy(&b[3], s, len);
  return encode_payload(b.data(), len + 3);
}

bool decode_command(const uint8_t* payload, size_t n, DecodedCommand& out) {
  out = DecodedCommand{};
  if (n < 1) return false;
  out.cmd = payload[0];
  if (n == 1) return true;
  if ((payload[1] == kArgInt || payload[1] == kArgNegInt) && n >= 4) {
    out.has_int = true;
    const int mag = get_u16(&payload[2]);
    out.value = payload[1] == kArgNegInt ? -mag : mag;
    return n == 4;
  }
  if (payload[1] == kArgString && n >= 3) {
    out.has_string = true;
    return static_cast<size_t>(payload[2]) + 3 == n;
  }
  return false;
}

size_t PacketParser::push(const uint8_t* data, size_t n) {
  size_t dropped = 0;
  if (n > kBuffer) {  // only the newest kBuffer bytes can matter
    dropped += n - kBuffer;
    data += n - kBuffer;
    n = kBuffer;
  }
  if (n_ + n > kBuffer) {
    const size_t k = n_ + n - kBuffer;
    drop_front(k);
    dropped += k;
  }
  std::memcpy(&buf_[n_], data, n);
  n_ += n;
  if (dropped) {
    garbage_bytes_ += static_cast<uint32_t>(dropped);
    ++resyncs_;
  }
  return dropped;
}

void PacketParser::drop_front(size_t k) {
  if (k >= n_) {
    n_ = 0;
    return;
  }
  std::memmove(buf_.data(), buf_.data() + k, n_ - k);
  n_ -= k;
}

PacketParser::Result PacketParser::next() {
  for (;;) {
    // Find the header.
    size_t skip = 0;
    while (skip < n_ && !(buf_[skip] == kHeader0 && (skip + 1 == n_ || buf_[skip + 1] == kHeader1))) ++skip;
    if (skip > 0) {
      garbage_bytes_ += static_cast<uint32_t>(skip);
      if (!in_garbage_) ++resyncs_;
      in_garbage_ = true;
      drop_front(skip);
    }
    if (n_ < 3) return Result::need_more;
    const size_t len = buf_[2];
    if (len < 3 || len > kMaxPayload + 2) {  // at least one payload byte and the checksum
      ++bad_lengths_;
      ++resyncs_;
      in_garbage_ = true;
      garbage_bytes_ += 1;
      drop_front(1);
      continue;
    }
    if (n_ < 3 + len) return Result::need_more;
    const size_t plen = len - 2;
    const uint16_t want = static_cast<uint16_t>((buf_[3 + plen] << 8) | buf_[4 + plen]);
    if (checksum(&buf_[3], plen) != want) {
      ++bad_checksums_;
      ++resyncs_;
      in_garbage_ = true;
      garbage_bytes_ += 1;
      drop_front(1);
      continue;
    }
    std::memcpy(packet_.data(), &buf_[3], plen);
    packet_size_ = plen;
    drop_front(3 + len);
    in_garbage_ = false;
    ++packets_;
    return Result::packet;
  }
}

}  // namespace lrnav::p3at
