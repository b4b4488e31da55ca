// SPDX-License-Identifier: MIT
// Fuzzes the Pioneer byte stream: any bytes, in any chunking, through the packet parser, the
// SIP and SYNC2 decoders and the odometry integrator (the driver's side), and through the
// simulated controller (the robot's side). Nothing may crash or read out of bounds; a decoded
// SIP must re-encode and decode to the same fields; the parser's buffer stays bounded.
#include <cstdint>
#include <cstring>

#include "drivers/p3at/odometry_integrator.h"
#include "drivers/p3at/protocol.h"
#include "drivers/p3at/sip.h"
#include "drivers/p3at_sim/sim_controller.h"

using namespace lrnav;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  p3at::PacketParser parser;
  p3at::OdometryIntegrator odo(size % 2 ? 1.0 : 0.465);
  p3at_sim::SimController sim;
  int64_t t = 0;
  size_t at = 0;
  while (at < size) {
    const size_t chunk = 1 + data[at] % 64;  // the first byte of each chunk sets its length
    const size_t n = at + 1 + chunk <= size ? chunk : size - at - 1;
    const uint8_t* p = data + at + 1;
    parser.push(p, n);
    while (parser.next() == p3at::PacketParser::Result::packet) {
      const uint8_t* pl = parser.payload();
      const size_t len = parser.payload_size();
      if (len == 0 || len > p3at::kMaxPayload) __builtin_trap();
      p3at::Sip s;
      if (p3at::decode_sip(pl, len, s) == p3at::SipError::ok) {
        odo.update(s.x, s.y, s.th);
        uint8_t buf[p3at::kMaxPayload];
        const size_t m = p3at::encode_sip(s, buf);
        p3at::Sip again;
        if (m == 0 || p3at::decode_sip(buf, m, again) != p3at::SipError::ok) __builtin_trap();
        if (again.x != s.x || again.th != s.th || again.sonar_count != s.sonar_count || again.flags != s.flags)
          __builtin_trap();
      }
      p3at::RobotId id;
      p3at::decode_sync2(pl, len, id);
      if (id.name.back() != '\0' && std::strlen(id.name.data()) >= id.name.size()) __builtin_trap();
      p3at::DecodedCommand c;
      p3at::decode_command(pl, len, c);
    }
    sim.receive(p, n, t);
    t += 7000;
    sim.step(t);
    uint8_t out[512];
    while (sim.take_output(out, sizeof out) > 0) {
    }
    at += 1 + n;
  }
  return 0;
}
