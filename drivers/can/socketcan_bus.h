// SPDX-License-Identifier: MIT
// CanBus over the kernel's SocketCAN (PF_CAN raw socket bound to one interface).
#pragma once

#include "drivers/can/can_frame.h"
#include "drivers/os/unique_fd.h"

namespace lrnav::can {

class SocketCanBus final : public CanBus {
 public:
  explicit SocketCanBus(const char* iface);
  Status open() override;
  void close() override;
  Status send(const CanFrame& f) override;
  Result<bool> receive(CanFrame& f) override;
  void wait(int timeout_ms) override;
  const char* describe() const override { return iface_; }

 private:
  char iface_[16] = {};
  os::UniqueFd fd_;
};

}  // namespace lrnav::can
