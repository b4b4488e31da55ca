// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <random>
#include <string>

#include "drivers/os/flight_recorder.h"
#include "tests/support/command.h"

namespace lrnav::os {
namespace {

std::string temp_path(const char* tag) {
  return std::string("/tmp/lrnav-fr-") + tag + "-" + std::to_string(::getpid()) + ".bin";
}

// Record content is a function of the sequence number, so the reader can check it.
FlightRecord make_tick(uint32_t seq_hint) {
  FlightRecord r;
  r.kind = FlightKind::tick;
  r.t_us = static_cast<int64_t>(seq_hint) * 33333;
  r.state = static_cast<uint8_t>(seq_hint % 7);
  r.tick.heading_deg = static_cast<float>(seq_hint % 360);
  r.tick.distance_m = static_cast<float>(seq_hint) * 0.001f;
  return r;
}

bool content_matches(const FlightRecord& r) {
  return r.kind == FlightKind::tick && r.t_us == static_cast<int64_t>(r.sequence) * 33333 &&
         r.state == r.sequence % 7 && r.tick.heading_deg == static_cast<float>(r.sequence % 360);
}

TEST(FlightRecord, EncodeDecodeRoundTripAndCrc) {
  FlightRecord r = make_tick(5);
  r.sequence = 5;
  FlightBytes b;
  encode_flight_record(r, b);
  FlightRecord back;
  ASSERT_TRUE(decode_flight_record(b.data(), kFlightRecordSize, back));
  EXPECT_EQ(back.sequence, 5u);
  EXPECT_TRUE(content_matches(back));
  for (int i = 0; i < kFlightRecordSize; ++i) {  // any flipped byte is caught
    FlightBytes c = b;
    c[static_cast<size_t>(i)] ^= 0x40;
    EXPECT_FALSE(decode_flight_record(c.data(), kFlightRecordSize, back)) << "byte " << i;
  }
  EXPECT_FALSE(decode_flight_record(b.data(), kFlightRecordSize - 1, back));
  // Known CRC-32 check value.
  EXPECT_EQ(crc32_ieee(reinterpret_cast<const uint8_t*>("123456789"), 9), 0xCBF43926u);
}

TEST(FlightRecorder, RingKeepsTheLastSlotsInOrderAndContinuesAfterReopen) {
  const std::string path = temp_path("ring");
  {
    FlightRecorder fr;
    ASSERT_TRUE(fr.open(path.c_str(), 100, 0).ok());
    for (uint32_t i = 1; i <= 250; ++i) {
      FlightRecord r = make_tick(i);
      ASSERT_TRUE(fr.append(r).ok());
    }
  }
  FlightReadResult res;
  ASSERT_TRUE(read_flight_file(path.c_str(), res).ok());
  ASSERT_EQ(res.records.size(), 100u);
  EXPECT_EQ(res.records.front().sequence, 151u);
  EXPECT_EQ(res.records.back().sequence, 250u);
  EXPECT_EQ(res.gaps, 0u);
  {
    FlightRecorder fr;
    ASSERT_TRUE(fr.open(path.c_str(), 100, 0).ok());
    EXPECT_EQ(fr.last_sequence(), 250u);
    FlightRecord r = make_tick(251);
    ASSERT_TRUE(fr.append(r).ok());
  }
  ASSERT_TRUE(read_flight_file(path.c_str(), res).ok());
  EXPECT_EQ(res.records.back().sequence, 251u);
  ::unlink(path.c_str());
}

TEST(FlightRecorder, RejectsFilesThatAreNotRecorderFiles) {
  const std::string path = temp_path("bad");
  FILE* f = std::fopen(path.c_str(), "wb");
  std::fputs("this is not a flight recorder file, it is far too short", f);
  std::fclose(f);
  FlightReadResult res;
  EXPECT_EQ(read_flight_file(path.c_str(), res).code, Errc::corrupt);
  EXPECT_EQ(read_flight_file("/nonexistent/lrnav.bin", res).code, Errc::io);
  ::unlink(path.c_str());
}

// Kills a writing process at random moments; everything up to the last complete record
// must read back, in order, with its content intact.
TEST(FlightRecorder, SurvivesSigkillAtRandomMoments) {
  if (std::strlen(LRNAV_EMULATOR) > 0) {
    // qemu-user's own threads can deadlock a forked child; the native suite runs this test.
    GTEST_SKIP() << "fork-and-kill test is not run under " << LRNAV_EMULATOR;
  }
  std::mt19937 rng(1234);
  const uint32_t slots = 4096;
  for (int trial = 0; trial < 12; ++trial) {
    const std::string path = temp_path("kill");
    ::unlink(path.c_str());
    int pipefd[2];
    ASSERT_EQ(::pipe(pipefd), 0);
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      ::close(pipefd[0]);
      FlightRecorder fr;
      if (!fr.open(path.c_str(), slots, 0, 16).ok()) ::_exit(3);
      const uint32_t opened = 0;
      if (::write(pipefd[1], &opened, sizeof opened) != sizeof opened) ::_exit(5);
      for (uint32_t i = 1;; ++i) {
        FlightRecord r = make_tick(i);
        if (!fr.append(r).ok()) ::_exit(4);
        if (i % 64 == 0) {  // tell the parent what is complete
          if (::write(pipefd[1], &i, sizeof i) != sizeof i) ::_exit(5);
        }
      }
    }
    ::close(pipefd[1]);
    uint32_t first = 1;  // wait until the recorder is open (a slow machine or an emulator)
    ASSERT_EQ(::read(pipefd[0], &first, sizeof first), static_cast<ssize_t>(sizeof first));
    ASSERT_EQ(first, 0u);
    ::usleep(static_cast<useconds_t>(20000 + rng() % 200000));
    ::kill(pid, SIGKILL);
    int st = 0;
    ::waitpid(pid, &st, 0);
    ASSERT_TRUE(WIFSIGNALED(st)) << "writer exited early with " << WEXITSTATUS(st);
    uint32_t reported = 0, v = 0;
    while (::read(pipefd[0], &v, sizeof v) == sizeof v) reported = v;
    ::close(pipefd[0]);

    FlightReadResult res;
    ASSERT_TRUE(read_flight_file(path.c_str(), res).ok());
    ASSERT_FALSE(res.records.empty());
    const uint32_t last = res.records.back().sequence;
    EXPECT_GE(last, reported) << "a record reported complete is missing";
    EXPECT_EQ(res.gaps, 0u);
    EXPECT_LE(res.torn, 1u);
    const uint32_t expect_count = last < slots ? last : slots;
    EXPECT_GE(res.records.size() + res.torn, expect_count);
    for (const FlightRecord& r : res.records) ASSERT_TRUE(content_matches(r)) << r.sequence;
    ::unlink(path.c_str());
  }
}

}  // namespace
}  // namespace lrnav::os

namespace lrnav::os {
namespace {

TEST(LrnavLog, PrintsRecorderFileAsCsvAndRejectsOtherFiles) {
  const std::string path = temp_path("cli");
  {
    FlightRecorder fr;
    ASSERT_TRUE(fr.open(path.c_str(), 64, 0).ok());
    for (uint32_t i = 1; i <= 3; ++i) {
      FlightRecord r = make_tick(i);
      ASSERT_TRUE(fr.append(r).ok());
    }
    FlightRecord e;
    e.kind = FlightKind::event;
    e.event.code = 7;
    std::strcpy(e.event.text, "follow->stop: end, near");
    ASSERT_TRUE(fr.append(e).ok());
  }
  const std::string lrnav = LRNAV_LRNAV_CMD;
  const test::CommandResult ok = test::run_command(lrnav + " log " + path + " 2>/dev/null");
  const std::string& csv = ok.out;
  EXPECT_EQ(ok.status, 0);
  EXPECT_EQ(csv.rfind("seq,t_s,kind,state", 0), 0u);
  EXPECT_NE(csv.find("\n1,0.033333,tick,1,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",event,"), std::string::npos);
  EXPECT_NE(csv.find("follow->stop: end  near"), std::string::npos) << csv;  // comma escaped
  const test::CommandResult bad = test::run_command(lrnav + " log /etc/hostname 2>&1");
  const std::string& err = bad.out;
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(err.find("not a flight-recorder file"), std::string::npos) << err;
  ::unlink(path.c_str());
}

}  // namespace
}  // namespace lrnav::os
