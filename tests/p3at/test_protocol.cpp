// SPDX-License-Identifier: MIT
// Packet framing and checksum against the byte examples of issue 6, and the parser's
// resynchronisation after garbage, bad checksums, bad lengths and arbitrary bytes.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "drivers/p3at/protocol.h"

namespace lrnav::p3at {
namespace {

std::vector<uint8_t> bytes(const Packet& p) { return {p.data(), p.data() + p.size}; }

TEST(Protocol, Sync0MatchesIssueExample) {
  EXPECT_EQ(bytes(encode_command(Cmd::sync0)), (std::vector<uint8_t>{0xFA, 0xFB, 0x03, 0x00, 0x00, 0x00}));
}

TEST(Protocol, Vel200MatchesIssueExample) {
  EXPECT_EQ(bytes(encode_command_int(Cmd::vel, 200)),
            (std::vector<uint8_t>{0xFA, 0xFB, 0x06, 0x0B, 0x3B, 0xC8, 0x00, 0xD3, 0x3B}));
}

TEST(Protocol, RvelMinus10MatchesIssueExample) {
  EXPECT_EQ(bytes(encode_command_int(Cmd::rvel, -10)),
            (std::vector<uint8_t>{0xFA, 0xFB, 0x06, 0x15, 0x1B, 0x0A, 0x00, 0x1F, 0x1B}));
}

TEST(Protocol, ChecksumOddByteIsXored) {
  const uint8_t p[] = {0x12, 0x34, 0x56};
  EXPECT_EQ(checksum(p, 3), static_cast<uint16_t>(0x1234 ^ 0x56));
  const uint8_t q[] = {0xFF, 0xFF, 0x00, 0x02};  // wraps modulo 2^16
  EXPECT_EQ(checksum(q, 4), 0x0001);
  const uint8_t one[] = {0x01};
  EXPECT_EQ(checksum(one, 1), 0x0001);
}

TEST(Protocol, OpenAndCloseAndEnable) {
  EXPECT_EQ(bytes(encode_command(kOpen)), (std::vector<uint8_t>{0xFA, 0xFB, 0x03, 0x01, 0x00, 0x01}));
  EXPECT_EQ(bytes(encode_command(kClose)), (std::vector<uint8_t>{0xFA, 0xFB, 0x03, 0x02, 0x00, 0x02}));
  // ENABLE 1: 04 3B 01 00 -> 0x043B + 0x0100 = 0x053B
  EXPECT_EQ(bytes(encode_command_int(Cmd::enable, 1)),
            (std::vector<uint8_t>{0xFA, 0xFB, 0x06, 0x04, 0x3B, 0x01, 0x00, 0x05, 0x3B}));
}

TEST(Protocol, IntArgumentIsClampedAndStringEncodes) {
  const Packet p = encode_command_int(Cmd::vel, 100000);
  DecodedCommand c;
  ASSERT_TRUE(decode_command(&p.bytes[3], p.size - 5u, c));
  EXPECT_EQ(c.value, 32767);
  const Packet s = encode_command_string(Cmd::config, "abc");
  EXPECT_EQ(s.size, 3 + 6 + 2);
  EXPECT_EQ(s.bytes[4], kArgString);
  EXPECT_EQ(s.bytes[5], 3);
  std::string too_long(300, 'x');
  EXPECT_EQ(encode_command_string(Cmd::config, too_long.c_str()).size, 0);
  EXPECT_EQ(encode_payload(nullptr, 0).size, 0);
}

TEST(Protocol, DecodeCommandRejectsMalformed) {
  DecodedCommand c;
  const uint8_t neg[] = {21, kArgNegInt, 10, 0};
  ASSERT_TRUE(decode_command(neg, 4, c));
  EXPECT_EQ(c.cmd, 21);
  EXPECT_EQ(c.value, -10);
  const uint8_t bad[] = {21, 0x77, 10, 0};
  EXPECT_FALSE(decode_command(bad, 4, c));
  const uint8_t trunc[] = {21, kArgInt, 10};
  EXPECT_FALSE(decode_command(trunc, 3, c));
  EXPECT_FALSE(decode_command(neg, 0, c));
}

void push(PacketParser& p, const Packet& k) { p.push(k.data(), k.size); }

TEST(PacketParser, ReadsBackToBackPackets) {
  PacketParser p;
  push(p, encode_command_int(Cmd::vel, 200));
  push(p, encode_command(Cmd::sync0));
  ASSERT_EQ(p.next(), PacketParser::Result::packet);
  ASSERT_EQ(p.payload_size(), 4u);
  EXPECT_EQ(p.payload()[0], 0x0B);
  ASSERT_EQ(p.next(), PacketParser::Result::packet);
  EXPECT_EQ(p.payload_size(), 1u);
  EXPECT_EQ(p.next(), PacketParser::Result::need_more);
  EXPECT_EQ(p.resyncs(), 0u);
}

TEST(PacketParser, ByteAtATime) {
  PacketParser p;
  const Packet k = encode_command_int(Cmd::rvel, -10);
  for (size_t i = 0; i + 1 < k.size; ++i) {
    p.push(&k.bytes[i], 1);
    EXPECT_EQ(p.next(), PacketParser::Result::need_more);
  }
  p.push(&k.bytes[k.size - 1], 1);
  EXPECT_EQ(p.next(), PacketParser::Result::packet);
}

TEST(PacketParser, SkipsGarbageBeforeAPacket) {
  PacketParser p;
  const uint8_t junk[] = {0x00, 0xFA, 0x13, 0xFB, 0xFA, 0xFA};
  p.push(junk, sizeof junk);
  push(p, encode_command_int(Cmd::vel, 200));
  ASSERT_EQ(p.next(), PacketParser::Result::packet);
  EXPECT_EQ(p.payload()[0], 0x0B);
  EXPECT_GE(p.garbage_bytes(), 5u);
  EXPECT_GE(p.resyncs(), 1u);
}

TEST(PacketParser, BadChecksumIsDroppedAndTheNextPacketFound) {
  PacketParser p;
  Packet bad = encode_command_int(Cmd::vel, 200);
  bad.bytes[bad.size - 1] ^= 0xFF;
  push(p, bad);
  push(p, encode_command_int(Cmd::rvel, -10));
  ASSERT_EQ(p.next(), PacketParser::Result::packet);
  EXPECT_EQ(p.payload()[0], 0x15);
  EXPECT_EQ(p.bad_checksums(), 1u);
  EXPECT_EQ(p.next(), PacketParser::Result::need_more);
}

TEST(PacketParser, HeaderHiddenInsideACorruptedPacketIsFound) {
  // A truncated packet (its last bytes lost) swallows the start of the next one; the
  // parser must rescan from the byte after the false header and find the real packet.
  PacketParser p;
  const Packet a = encode_command_int(Cmd::vel, 200);
  const Packet b = encode_command_int(Cmd::rvel, -10);
  p.push(a.data(), 5);  // FA FB 06 0B 3B, the rest lost
  push(p, b);
  ASSERT_EQ(p.next(), PacketParser::Result::packet);
  EXPECT_EQ(p.payload()[0], 0x15);
}

TEST(PacketParser, BadLengthsAreSkipped) {
  PacketParser p;
  const uint8_t zero_len[] = {0xFA, 0xFB, 0x00, 0xFA, 0xFB, 0xFF};
  p.push(zero_len, sizeof zero_len);
  push(p, encode_command(Cmd::sync0));
  ASSERT_EQ(p.next(), PacketParser::Result::packet);
  EXPECT_EQ(p.payload_size(), 1u);
  EXPECT_EQ(p.bad_lengths(), 2u);
}

TEST(PacketParser, FuzzedBytesNeverBreakIt) {
  // Any byte sequence: the parser keeps running, its buffer bounded, and a valid packet
  // after the noise is always found.
  std::mt19937 rng(7);
  for (int round = 0; round < 300; ++round) {
    PacketParser p;
    std::vector<uint8_t> noise(rng() % 700);
    for (auto& b : noise) b = static_cast<uint8_t>(rng() % 4 == 0 ? 0xFA + rng() % 2 : rng());
    p.push(noise.data(), noise.size());
    while (p.next() == PacketParser::Result::packet) {
    }
    // A stuck half-packet may claim up to 204 bytes; flush it with 210 zero bytes, which
    // can never form a header.
    std::vector<uint8_t> zeros(210, 0);
    p.push(zeros.data(), zeros.size());
    while (p.next() == PacketParser::Result::packet) {
    }
    push(p, encode_command_int(Cmd::vel, 123));
    bool found = false;
    while (p.next() == PacketParser::Result::packet) found = found || (p.payload()[0] == 0x0B && p.payload()[2] == 123);
    EXPECT_TRUE(found) << "round " << round;
  }
}

TEST(PacketParser, OverflowDropsOldestBytes) {
  PacketParser p;
  std::vector<uint8_t> big(PacketParser::kBuffer + 100, 0x11);
  EXPECT_GE(p.push(big.data(), big.size()), 100u);
  EXPECT_EQ(p.next(), PacketParser::Result::need_more);
  push(p, encode_command(Cmd::sync0));
  EXPECT_EQ(p.next(), PacketParser::Result::packet);
}

}  // namespace
}  // namespace lrnav::p3at
