// SPDX-License-Identifier: MIT
// lrnav_can_sim_drives IFACE LEFT_NODE RIGHT_NODE SECONDS: two simulated CiA 402 drives on a
// SocketCAN interface (the VM test runs `lrnav base --port can:vcan0` against them).
#include <time.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>

#include "drivers/can/sim_drive_runner.h"
#include "drivers/can/socketcan_bus.h"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }
int64_t mono_us() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: lrnav_can_sim_drives IFACE LEFT_NODE RIGHT_NODE SECONDS\n");
    return 2;
  }
  const int l = std::atoi(argv[2]), r = std::atoi(argv[3]);
  const double seconds = std::atof(argv[4]);
  if (l < 1 || l > 127 || r < 1 || r > 127 || l == r || seconds <= 0) {
    std::fprintf(stderr, "lrnav_can_sim_drives: node ids must be distinct in [1, 127], SECONDS > 0\n");
    return 2;
  }
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  lrnav::can::SocketCanBus bus(argv[1]);
  lrnav::can::SimDrive left(static_cast<uint8_t>(l)), right(static_cast<uint8_t>(r));
  lrnav::can::SimDriveRunner runner(bus, left, right);
  const lrnav::Status s = runner.start(mono_us());
  if (!s) {
    std::fprintf(stderr, "lrnav_can_sim_drives: cannot open %s: %s\n", argv[1], lrnav::errc_name(s.code));
    return 1;
  }
  std::printf("sim drives %d and %d on %s\n", l, r, argv[1]);
  std::fflush(stdout);
  const int64_t end = mono_us() + static_cast<int64_t>(seconds * 1e6);
  while (!g_stop && mono_us() < end) {
    bus.wait(2);
    if (!runner.poll(mono_us())) break;
  }
  std::printf("sim drives: %u frames in, %u out, %u send errors; left %s, right %s\n", runner.frames_in(),
              runner.frames_out(), runner.send_errors(), lrnav::can::drive_state_name(left.state()),
              lrnav::can::drive_state_name(right.state()));
  return 0;
}
