// SPDX-License-Identifier: MIT
// hal::Base for a Pioneer 3-AT controller over serial or TCP (issue 6).
//
// Connection state machine (LinkState): closed -> sync0 -> sync1 -> sync2 -> [config] ->
// opening -> ready. Silence longer than link_timeout_ms in ready -> stale: zero velocity is
// commanded at once and the base reports BaseState::lost; a valid SIP brings it back to
// ready (one missed SIP costs a momentary stop, not a reconnect). Silence longer than
// reconnect_after_ms, or the peer closing the link -> lost: the port is reopened and the
// handshake restarted after reconnect_backoff_ms. Each SYNC step is resent
// on timeout up to sync_retries times; an out-of-order answer restarts from SYNC0; a SIP
// during the handshake (the controller was left open) is answered with CLOSE and a restart.
// Motion is accepted only while the SIPs confirm the motors are enabled (flags bit 0);
// commands are clamped to the configured limits. A PULSE goes out whenever nothing else
// was sent for pulse_ms. All storage is fixed: no heap after construction.
#pragma once

#include <array>
#include <cstdint>
#include <memory>

#include "drivers/p3at/odometry_integrator.h"
#include "drivers/p3at/port_spec.h"
#include "drivers/p3at/protocol.h"
#include "drivers/p3at/sip.h"
#include "drivers/p3at/transport.h"
#include "hal/base.h"
#include "hal/log.h"

namespace lrnav::p3at {

struct P3atConfig {
  PortSpec port;                      // serial:/tcp: (see port_spec.h)
  int host_baud = 0;                  // after OPEN switch to this rate with HOSTBAUD; 0 = stay
  double distance_unit_mm = 1.0;      // SIP x/y units: 1.0 current firmware, 0.465 older
  double diff_conv_factor = 0.0034;   // rad/s per mm/s of (right - left)/2 (p3at.p DiffConvFactor)
  float max_speed_mps = 0.5f;         // |v| limit
  float max_turn_radps = 1.0f;        // |w| limit
  int max_accel_mmps2 = 0;            // SETA at connect; 0 = leave the controller's value
  bool request_config = false;        // send CONFIG and wait for the 0x20 packet
  int sync_timeout_ms = 300;          // per SYNC step
  int sync_retries = 3;               // resends of one SYNC step before restarting
  int connect_timeout_ms = 5000;      // open() gives up after this
  int link_timeout_ms = 150;          // no valid packet for this long -> stale, zero velocity
  int reconnect_after_ms = 1000;      // no valid packet for this long -> lost, reconnect
  int pulse_ms = 500;                 // PULSE when nothing else was sent for this long
  int resend_ms = 200;                // a non-zero velocity is repeated this often
  int enable_retry_ms = 500;          // ENABLE 1 repeated until the SIP confirms it
  int enable_fault_ms = 1500;         // motors still not enabled after this -> fault
  int reconnect_backoff_ms = 500;     // lost -> next connection attempt
  int no_echo_mm = 5000;              // sonar ranges at or above this are "no echo" (invalid)
};

enum class LinkState : uint8_t { closed, sync0, sync1, sync2, config, opening, ready, stale, lost };
const char* link_state_name(LinkState s);

class P3atBase final : public hal::Base {
 public:
  // The transport is made from cfg.port (serial or tcp).
  P3atBase(const P3atConfig& cfg, hal::Log& log);
  // For tests: an explicit transport.
  P3atBase(const P3atConfig& cfg, hal::Log& log, std::unique_ptr<Transport> transport);
  ~P3atBase() override;
  P3atBase(const P3atBase&) = delete;
  P3atBase& operator=(const P3atBase&) = delete;

  Status open() override;
  void close() override;
  Status enable_motors(bool on) override;
  Status command_velocity(float v_mps, float w_radps) override;
  // now_us must be CLOCK_MONOTONIC microseconds (the firmware's clock); open() uses it too.
  Status update(int64_t now_us) override;
  hal::Odometry odometry() const override { return odom_; }
  hal::BaseStatus status() const override;
  int sonar_count() const override { return hal::kMaxSonars; }
  hal::SonarReading sonar(int index) const override;
  hal::SonarPose sonar_pose(int index) const override;
  hal::BaseInfo info() const override;

  // Introspection for tests and diagnostics.
  LinkState link_state() const { return state_; }
  const RobotId& robot_id() const { return robot_; }
  const Sip& last_sip() const { return sip_; }
  uint32_t connects() const { return connects_; }
  uint32_t pulses_sent() const { return pulses_; }
  uint32_t stale_events() const { return stale_events_; }
  bool config_received() const { return config_received_; }
  // The velocity the driver is currently commanding (after clamping), SI.
  float commanded_v() const { return cmd_v_; }
  float commanded_w() const { return cmd_w_; }

 private:
  void start_attempt(int64_t now);
  void send_sync(int k, int64_t now);
  void on_packet(const uint8_t* p, size_t n, int64_t now);
  void on_sip(const Sip& s, int64_t now);
  void enter_ready(int64_t now);
  void link_lost(int64_t now, const char* why);
  void go_stale(int64_t now);
  Status send(const Packet& p, int64_t now);
  void send_velocity(int64_t now);
  void fail(const char* why);

  P3atConfig cfg_;
  hal::Log& log_;
  std::unique_ptr<Transport> transport_;
  PacketParser parser_;
  OdometryIntegrator integ_;
  LinkState state_ = LinkState::closed;
  int64_t state_since_us_ = 0;
  int64_t last_now_us_ = 0;  // the latest time handed to update() (CLOCK_MONOTONIC us)
  int64_t deadline_us_ = 0;
  int64_t last_rx_us_ = 0;
  int64_t last_tx_us_ = 0;
  int64_t last_vel_tx_us_ = 0;
  int64_t enable_sent_us_ = 0;
  int64_t enable_wanted_since_us_ = 0;
  int tries_ = 0;
  bool want_enabled_ = false;
  bool motors_on_ = false;  // as the last SIP reports
  bool config_received_ = false;
  bool have_sip_ = false;
  float cmd_v_ = 0.0f, cmd_w_ = 0.0f;
  int sent_vel_ = 0, sent_rvel_ = 0;
  bool vel_dirty_ = false;
  Sip sip_{};
  RobotId robot_{};
  hal::Odometry odom_{};
  std::array<hal::SonarReading, hal::kMaxSonars> sonars_{};
  uint32_t failures_ = 0;
  uint32_t connects_ = 0;
  uint32_t pulses_ = 0;
  uint32_t bad_sips_ = 0;
  uint32_t stale_events_ = 0;
};

}  // namespace lrnav::p3at
