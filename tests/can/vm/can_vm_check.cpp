// SPDX-License-Identifier: MIT
// lrnav_can_vm_check IFACE: the CiA 402 base over the kernel's SocketCAN (vcan in the VM)
// against two simulated drives served on another socket of the same interface. Prints one
// line per check and exits 0 only if all pass.
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <memory>
#include <mutex>
#include <thread>

#include "drivers/can/can_base.h"
#include "drivers/can/sim_drive_runner.h"
#include "drivers/can/socketcan_bus.h"

using namespace lrnav;

namespace {

int64_t mono_us() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

class PrintLog final : public hal::Log {
 public:
  void write(hal::LogLevel, const char* c, const char* m) override { std::printf("  log %s: %s\n", c, m); }
};

int g_failed = 0;
void check(bool ok, const char* what) {
  std::printf("%s: %s\n", ok ? "PASS" : "FAIL", what);
  std::fflush(stdout);
  if (!ok) ++g_failed;
}

}  // namespace

int main(int argc, char** argv) {
  const char* iface = argc > 1 ? argv[1] : "vcan0";
  can::SocketCanBus sim_bus(iface);
  can::SimDrive left(1), right(2);
  can::SimDriveRunner runner(sim_bus, left, right);
  std::mutex mu;  // guards the drives between the runner thread and the checks
  if (!runner.start(mono_us())) {
    std::printf("FAIL: cannot open %s for the simulated drives\n", iface);
    return 1;
  }
  std::atomic<bool> stop{false};
  std::thread sim([&] {
    while (!stop) {
      sim_bus.wait(2);
      std::lock_guard<std::mutex> lock(mu);
      runner.poll(mono_us());
    }
  });
  const auto with = [&](auto f) {
    std::lock_guard<std::mutex> lock(mu);
    return f();
  };

  PrintLog log;
  log.threshold = hal::LogLevel::notice;
  can::CanBaseConfig cfg;
  can::CanBase base(cfg, log, std::make_unique<can::SocketCanBus>(iface));
  const auto run = [&](int ms, auto pred) {
    const int64_t end = mono_us() + int64_t{ms} * 1000;
    while (mono_us() < end) {
      usleep(2000);
      base.update(mono_us());
      if (pred()) return true;
    }
    return static_cast<bool>(pred());
  };

  int64_t t0 = mono_us();
  check(base.open().ok(), "open: both drives configured over SDO, NMT started, switched on");
  std::printf("  connected in %lld ms\n", static_cast<long long>((mono_us() - t0) / 1000));
  check(with([&] { return left.mapping_ok() && right.mapping_ok() && left.mode() == 3 && right.heartbeat_ms() == 100; }),
        "drives in profile velocity mode with the PDO mapping and a 100 ms heartbeat");
  check(base.status().state == hal::BaseState::connected && base.sonar_count() == 0, "state connected, no sonars");
  base.enable_motors(true);
  check(run(1000, [&] { return base.status().state == hal::BaseState::enabled; }), "enable: controlword 15, operation enabled");
  base.command_velocity(0.3f, 0.0f);
  run(1000, [] { return false; });
  const int32_t tl = with([&] { return left.target_velocity(); }), tr = with([&] { return right.target_velocity(); });
  std::printf("  targets left %d right %d, odometry x %.3f m\n", tl, tr, base.odometry().x_m);
  check(tr > 0 && tl == -tr, "0.3 m/s: right wheel forward, mirrored left motor negative");
  check(base.odometry().x_m > 0.15, "odometry from the actual velocities (0x606C)");

  with([&] {
    right.set_silent(true);
    return 0;
  });
  t0 = mono_us();
  const bool lost = run(1000, [&] { return base.status().state == hal::BaseState::lost; });
  const long long lost_ms = (mono_us() - t0) / 1000;
  std::printf("  link loss detected after %lld ms\n", lost_ms);
  run(60, [] { return false; });
  check(lost && lost_ms <= 200, "silent drive: lost within 200 ms");
  check(with([&] { return left.target_velocity(); }) == 0, "the other wheel commanded to zero");
  with([&] {
    right.set_silent(false);
    runner.power_cycle(1, mono_us());
    return 0;
  });
  check(run(4000, [&] { return base.status().state == hal::BaseState::enabled; }), "drive back: configured again, enabled");

  with([&] {
    runner.fault(0, mono_us());
    return 0;
  });
  check(run(500, [&] { return base.status().state == hal::BaseState::fault; }), "drive fault reported");
  check(run(3000, [&] { return base.status().state == hal::BaseState::enabled; }) && base.fault_resets() >= 1,
        "fault reset (0x80), operation enabled again");

  base.close();
  usleep(50000);
  check(with([&] { return right.state() == can::DriveState::ready_to_switch_on && right.nmt_state() == can::NmtState::pre_operational; }),
        "close: operation off, drives pre-operational");
  stop = true;
  sim.join();
  std::printf("%s: %d check(s) failed; simulated drives saw %u frames, sent %u\n", g_failed ? "FAIL" : "PASS", g_failed,
              runner.frames_in(), runner.frames_out());
  return g_failed ? 1 : 0;
}
