// SPDX-License-Identifier: MIT
// Steady-state heap check of the base drivers, run under the LD_PRELOAD allocation counter
// (tests/alloc): connects, enables the motors and then drives for a given time. Two runs of
// different length must allocate the same number of times: nothing after connecting.
//   base_alloc_probe p3at SECONDS   the Pioneer driver against the simulated controller (pty)
//   base_alloc_probe can TICKS      the CAN driver against simulated drives (manual clock)
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "drivers/can/can_base.h"
#include "drivers/can/sim_bus.h"
#include "drivers/p3at/p3at_base.h"
#include "drivers/p3at_sim/sim_server.h"

using namespace lrnav;

static int run_p3at(double seconds) {
  p3at_sim::SimServer server;
  if (!server.serve_pty()) return 77;
  p3at::P3atConfig cfg;
  char err[128];
  if (!p3at::parse_port_spec((std::string("serial:") + server.slave_path()).c_str(), cfg.port, err, sizeof err)) return 2;
  hal::NullLog log;
  p3at::P3atBase base(cfg, log);
  if (!base.open() || !base.enable_motors(true)) return 1;
  const int64_t end = p3at::monotonic_us() + static_cast<int64_t>(seconds * 1e6);
  int i = 0;
  while (p3at::monotonic_us() < end) {
    base.update(p3at::monotonic_us());
    base.command_velocity(0.2f * static_cast<float>(std::sin(i * 0.01)), 0.1f);
    (void)base.odometry();
    (void)base.status();
    (void)base.sonar(i % 16);
    ++i;
    usleep(5000);
  }
  return base.status().state == hal::BaseState::enabled ? 0 : 1;
}

static int run_can(long ticks) {
  hal::ManualClock clock;
  clock.set_us(1000000);
  can::SimDrive left(1), right(2);
  hal::NullLog log;
  can::CanBase base({}, log, std::make_unique<can::SimCanBus>(left, right, clock, &clock), &clock);
  if (!base.open() || !base.enable_motors(true)) return 1;
  for (long i = 0; i < ticks; ++i) {
    clock.advance_us(5000);
    base.update(clock.now_us());
    base.command_velocity(0.2f, 0.1f * static_cast<float>(i % 3));
  }
  return base.status().state == hal::BaseState::enabled ? 0 : 1;
}

int main(int argc, char** argv) {
  if (argc != 3) return 2;
  if (std::strcmp(argv[1], "p3at") == 0) return run_p3at(std::atof(argv[2]));
  if (std::strcmp(argv[1], "can") == 0) return run_can(std::atol(argv[2]));
  return 2;
}
