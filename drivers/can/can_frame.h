// SPDX-License-Identifier: MIT
// A classic CAN 2.0A frame and the bus the CAN drivers talk through. SocketCanBus
// (socketcan_bus.h) is the kernel's; SimCanBus (sim_bus.h) connects simulated drives in
// process, so the protocol and state machines are tested without a kernel.
#pragma once

#include <array>
#include <cstdint>

#include "core/status.h"

namespace lrnav::can {

struct CanFrame {
  uint32_t id = 0;  // 11-bit identifier
  uint8_t len = 0;  // 0..8
  std::array<uint8_t, 8> data{};
};

class CanBus {
 public:
  virtual ~CanBus() = default;
  virtual Status open() = 0;
  virtual void close() = 0;
  virtual Status send(const CanFrame& f) = 0;
  // Non-blocking: true and a frame if one is waiting, false if none.
  virtual Result<bool> receive(CanFrame& f) = 0;
  // Waits up to timeout_ms for a frame to become readable.
  virtual void wait(int timeout_ms) = 0;
  virtual const char* describe() const = 0;
};

}  // namespace lrnav::can
