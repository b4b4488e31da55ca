// SPDX-License-Identifier: MIT
// Fuzzes CAN traffic: arbitrary frames (ids near the drives' COB-IDs, any length and data)
// arrive at a running CiA 402 base while the simulated drives also receive them. Nothing may
// crash; the base never commands a wheel velocity unless both drives report operation
// enabled and the motors were enabled.
#include <cstdint>
#include <memory>

#include "drivers/can/can_base.h"
#include "drivers/can/sim_bus.h"

using namespace lrnav;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  hal::ManualClock clock;
  clock.set_us(1000000);
  can::SimDrive left(1), right(2);
  auto owned = std::make_unique<can::SimCanBus>(left, right, clock, &clock);
  can::SimCanBus* bus = owned.get();
  hal::NullLog log;
  can::CanBaseConfig cfg;
  cfg.connect_timeout_ms = 600;
  can::CanBase base(cfg, log, std::move(owned), &clock);
  if (base.open().ok()) base.enable_motors(true);
  static const uint32_t kIds[] = {0x000, 0x081, 0x082, 0x181, 0x182, 0x201, 0x202, 0x581, 0x582, 0x601, 0x602, 0x701, 0x702};
  size_t at = 0;
  while (at + 2 <= size) {
    can::CanFrame f;
    f.id = data[at] < 200 ? kIds[data[at] % 13] : static_cast<uint32_t>(data[at]) << 3;
    f.len = static_cast<uint8_t>(data[at + 1] % 9);
    at += 2;
    for (uint8_t i = 0; i < f.len && at < size; ++i) f.data[i] = data[at++];
    bus->inject(f);           // to the base
    bus->send(f);             // and to the drives
    clock.advance_us(3000);
    base.update(clock.now_us());
    base.command_velocity(0.3f, 0.2f);
    const bool moving = base.target_counts(0) != 0 || base.target_counts(1) != 0;
    if (moving && base.status().state != hal::BaseState::enabled) __builtin_trap();
  }
  return 0;
}
