// SPDX-License-Identifier: MIT
#include "firmware/base_factory.h"

#include <time.h>

#include <cmath>

#include "drivers/can/can_base.h"
#include "drivers/can/socketcan_bus.h"
#include "drivers/p3at/p3at_base.h"
#include "drivers/p3at/port_spec.h"

namespace lrnav::fw {

int64_t base_clock_us() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

Result<std::unique_ptr<hal::Base>> make_base(const BaseConfig& cfg, hal::Log& log, std::string* err) {
  p3at::PortSpec spec;
  char msg[256];
  if (!p3at::parse_port_spec(cfg.port.c_str(), spec, msg, sizeof msg)) {
    if (err) *err = msg;
    return Errc::invalid_argument;
  }
  constexpr double kPi = 3.14159265358979323846;
  if (spec.kind == p3at::PortKind::can) {
    can::CanBaseConfig c;
    c.left_node = static_cast<uint8_t>(cfg.can.left_node);
    c.right_node = static_cast<uint8_t>(cfg.can.right_node);
    c.heartbeat_timeout_ms = cfg.can.heartbeat_timeout_ms;
    c.heartbeat_period_ms = cfg.can.heartbeat_period_ms;
    c.sdo_timeout_ms = cfg.can.sdo_timeout_ms;
    c.wheel_radius_m = cfg.can.wheel_radius_m;
    c.track_m = cfg.can.track_m;
    c.counts_per_rev = cfg.can.counts_per_rev;
    c.left_inverted = cfg.can.left_inverted;
    c.right_inverted = cfg.can.right_inverted;
    c.max_speed_mps = static_cast<float>(cfg.max_speed_mps);
    c.max_turn_radps = static_cast<float>(cfg.max_turn_dps * kPi / 180.0);
    c.connect_timeout_ms = cfg.connect_timeout_ms;
    auto bus = std::make_unique<can::SocketCanBus>(spec.path.data());
    return std::unique_ptr<hal::Base>(std::make_unique<can::CanBase>(c, log, std::move(bus)));
  }
  p3at::P3atConfig c;
  c.port = spec;
  c.host_baud = cfg.p3at.host_baud;
  c.distance_unit_mm = cfg.p3at.distance_unit_mm;
  c.diff_conv_factor = cfg.p3at.diff_conv_factor;
  c.request_config = cfg.p3at.request_config;
  c.max_accel_mmps2 = cfg.p3at.max_accel_mmps2;
  c.max_speed_mps = static_cast<float>(cfg.max_speed_mps);
  c.max_turn_radps = static_cast<float>(cfg.max_turn_dps * kPi / 180.0);
  c.link_timeout_ms = cfg.link_timeout_ms;
  c.reconnect_after_ms = cfg.reconnect_after_ms;
  c.connect_timeout_ms = cfg.connect_timeout_ms;
  return std::unique_ptr<hal::Base>(std::make_unique<p3at::P3atBase>(c, log));
}

}  // namespace lrnav::fw
