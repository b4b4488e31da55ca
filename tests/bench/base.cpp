// SPDX-License-Identifier: MIT
// Base drivers' per-tick costs: the Pioneer packet parser and SIP decoder on a stream of
// SIPs, command encoding, and one CanBase control tick against simulated drives.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "drivers/can/can_base.h"
#include "drivers/can/sim_bus.h"
#include "drivers/p3at/protocol.h"
#include "drivers/p3at/sip.h"

namespace {

using namespace lrnav;

std::vector<uint8_t> sip_stream(int n) {
  p3at::Sip s;
  s.sonar_count = 8;
  for (int i = 0; i < 8; ++i) s.sonars[static_cast<size_t>(i)] = {static_cast<uint8_t>(i), 1000};
  s.has_io = true;
  s.has_battery_x10 = true;
  std::vector<uint8_t> out;
  uint8_t buf[p3at::kMaxPayload];
  for (int i = 0; i < n; ++i) {
    s.x = static_cast<uint16_t>(i * 10);
    const p3at::Packet p = p3at::encode_payload(buf, p3at::encode_sip(s, buf));
    out.insert(out.end(), p.data(), p.data() + p.size);
  }
  return out;
}

void BM_P3atParseAndDecodeSips(benchmark::State& st) {
  const std::vector<uint8_t> bytes = sip_stream(100);
  for (auto _ : st) {
    p3at::PacketParser parser;
    int n = 0;
    for (size_t at = 0; at < bytes.size(); at += 64) {  // as it arrives from the line, in chunks
      parser.push(bytes.data() + at, std::min<size_t>(64, bytes.size() - at));
      while (parser.next() == p3at::PacketParser::Result::packet) {
        p3at::Sip s;
        n += p3at::decode_sip(parser.payload(), parser.payload_size(), s) == p3at::SipError::ok;
      }
    }
    benchmark::DoNotOptimize(n);
  }
  st.SetBytesProcessed(static_cast<int64_t>(st.iterations()) * static_cast<int64_t>(bytes.size()));
  st.SetItemsProcessed(static_cast<int64_t>(st.iterations()) * 100);
}
BENCHMARK(BM_P3atParseAndDecodeSips);

void BM_P3atEncodeVelocity(benchmark::State& st) {
  int v = 0;
  for (auto _ : st) {
    p3at::Packet a = p3at::encode_command_int(p3at::Cmd::vel, v++ % 500);
    p3at::Packet b = p3at::encode_command_int(p3at::Cmd::rvel, -(v % 90));
    benchmark::DoNotOptimize(a);
    benchmark::DoNotOptimize(b);
  }
}
BENCHMARK(BM_P3atEncodeVelocity);

void BM_CanBaseTick(benchmark::State& st) {
  hal::ManualClock clock;
  clock.set_us(1000000);
  can::SimDrive left(1), right(2);
  hal::NullLog log;
  can::CanBase base({}, log, std::make_unique<can::SimCanBus>(left, right, clock, &clock), &clock);
  if (!base.open() || !base.enable_motors(true)) {
    st.SkipWithError("CAN base did not come up");
    return;
  }
  for (int i = 0; i < 100; ++i) {
    clock.advance_us(5000);
    base.update(clock.now_us());
  }
  for (auto _ : st) {  // one 5 ms tick, including the simulated drives' work
    clock.advance_us(5000);
    base.command_velocity(0.3f, 0.1f);
    base.update(clock.now_us());
  }
}
BENCHMARK(BM_CanBaseTick);

}  // namespace
