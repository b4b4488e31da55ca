// SPDX-License-Identifier: MIT
#include "drivers/can/can_base.h"

#include <time.h>

#include <cmath>
#include <cstdio>
#include <cstring>

namespace lrnav::can {

namespace {
constexpr const char* kTag = "can";
constexpr double kPi = 3.14159265358979323846;
int64_t ms(int v) { return int64_t{v} * 1000; }
}  // namespace

const char* drive_step_name(DriveStep s) {
  switch (s) {
    case DriveStep::idle: return "idle";
    case DriveStep::configuring: return "configuring";
    case DriveStep::starting: return "starting";
    case DriveStep::switching_on: return "switching_on";
    case DriveStep::ready: return "ready";
    case DriveStep::lost: return "lost";
  }
  return "unknown";
}

CanBase::CanBase(const CanBaseConfig& cfg, hal::Log& log, std::unique_ptr<CanBus> bus, hal::Clock* clock)
    : cfg_(cfg), log_(log), bus_(std::move(bus)), clock_(clock) {
  drives_[0].node = cfg.left_node;
  drives_[0].inverted = cfg.left_inverted;
  drives_[1].node = cfg.right_node;
  drives_[1].inverted = cfg.right_inverted;
  for (Drive& d : drives_)
    config_sequence(d.node, static_cast<uint16_t>(cfg.heartbeat_period_ms), static_cast<uint16_t>(cfg.tpdo_event_ms), d.seq);
}

CanBase::~CanBase() { close(); }

int64_t CanBase::clock_now() const {
  if (clock_) return clock_->now_us();
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

int32_t CanBase::to_counts(double wheel_mps, bool inverted) const {
  const double c = wheel_mps / (2.0 * kPi * cfg_.wheel_radius_m) * cfg_.counts_per_rev;
  const double s = inverted ? -c : c;
  return static_cast<int32_t>(std::lround(s > 2.0e9 ? 2.0e9 : s < -2.0e9 ? -2.0e9 : s));
}

double CanBase::to_mps(int32_t counts, bool inverted) const {
  const double v = static_cast<double>(counts) / cfg_.counts_per_rev * 2.0 * kPi * cfg_.wheel_radius_m;
  return inverted ? -v : v;
}

void CanBase::send_sdo(Drive& d, int64_t now) {
  const SdoWrite& w = d.seq[d.sdo_index];
  bus_->send(sdo_download(d.node, w.index, w.sub, w.value, w.size));
  d.sdo_deadline_us = now + ms(cfg_.sdo_timeout_ms);
}

void CanBase::start_drive(Drive& d, int64_t now) {
  d.step = DriveStep::configuring;
  d.step_since_us = now;
  d.sdo_index = 0;
  d.sdo_tries = 0;
  d.heartbeat_seen = false;
  d.have_status = false;
  d.ds = DriveState::unknown;
  d.velocity = 0;
  d.target = 0;
  d.controlword = kCwShutdown;
  bus_->send(nmt(NmtCommand::pre_operational, d.node));  // SDO configuration happens in pre-operational
  send_sdo(d, now);
}

void CanBase::drive_lost(Drive& d, int64_t now, const char* why) {
  ++failures_;
  logf(log_, hal::LogLevel::warning, kTag, "drive %u: %s (failure %u)", d.node, why, failures_);
  d.step = DriveStep::lost;
  d.step_since_us = now;
  d.velocity = 0;
  cmd_v_ = cmd_w_ = 0.0f;
  // Stop both wheels at once: zero target, operation disabled.
  for (Drive& o : drives_) {
    o.target = 0;
    if (o.step == DriveStep::ready || o.step == DriveStep::switching_on) {
      o.controlword = kCwSwitchOn;
      bus_->send(rpdo1(o.node, o.controlword, 0));
    }
  }
}

Status CanBase::open() {
  if (!bus_) return Errc::invalid_argument;
  Status s = bus_->open();
  if (!s) {
    logf(log_, hal::LogLevel::error, kTag, "cannot open CAN interface %s: %s (%s)", bus_->describe(), errc_name(s.code),
         s.sys_errno ? std::strerror(s.sys_errno) : "no OS error");
    return s;
  }
  open_ = true;
  int64_t now = clock_now();
  last_now_us_ = now;
  for (Drive& d : drives_) start_drive(d, now);
  const int64_t give_up = now + ms(cfg_.connect_timeout_ms);
  while (now < give_up) {
    bus_->wait(5);
    now = clock_now();
    update(now);
    if (drives_[0].step == DriveStep::ready && drives_[1].step == DriveStep::ready) {
      logf(log_, hal::LogLevel::notice, kTag, "drives %u and %u ready on %s", drives_[0].node, drives_[1].node,
           bus_->describe());
      return {};
    }
  }
  ++failures_;
  logf(log_, hal::LogLevel::error, kTag, "drives not ready within %d ms (left %s, right %s)", cfg_.connect_timeout_ms,
       drive_step_name(drives_[0].step), drive_step_name(drives_[1].step));
  close();
  return Errc::timeout;
}

void CanBase::close() {
  if (open_ && bus_) {
    for (Drive& d : drives_) {
      bus_->send(rpdo1(d.node, kCwShutdown, 0));  // operation off, wheels stopped
      bus_->send(nmt(NmtCommand::pre_operational, d.node));
      d.step = DriveStep::idle;
    }
    bus_->close();
  }
  open_ = false;
  want_enabled_ = false;
  cmd_v_ = cmd_w_ = 0.0f;
}

Status CanBase::enable_motors(bool on) {
  if (!on) {
    want_enabled_ = false;
    cmd_v_ = cmd_w_ = 0.0f;
    for (Drive& d : drives_) d.target = 0;
    return {};
  }
  if (!open_) return Errc::disconnected;
  if (drives_[0].step != DriveStep::ready || drives_[1].step != DriveStep::ready) return Errc::bad_state;
  want_enabled_ = true;
  return {};
}

bool CanBase::both_enabled() const {
  return drives_[0].step == DriveStep::ready && drives_[1].step == DriveStep::ready &&
         drives_[0].ds == DriveState::operation_enabled && drives_[1].ds == DriveState::operation_enabled;
}

Status CanBase::command_velocity(float v_mps, float w_radps) {
  if (!std::isfinite(v_mps) || !std::isfinite(w_radps)) {
    cmd_v_ = cmd_w_ = 0.0f;
    return Errc::invalid_argument;
  }
  if (!open_) return Errc::disconnected;
  if (!want_enabled_ || !both_enabled()) {
    cmd_v_ = cmd_w_ = 0.0f;
    const bool lost = drives_[0].step == DriveStep::lost || drives_[1].step == DriveStep::lost;
    return lost ? Errc::disconnected : Errc::bad_state;
  }
  const float vmax = cfg_.max_speed_mps, wmax = cfg_.max_turn_radps;
  cmd_v_ = v_mps > vmax ? vmax : v_mps < -vmax ? -vmax : v_mps;
  cmd_w_ = w_radps > wmax ? wmax : w_radps < -wmax ? -wmax : w_radps;
  return {};
}

void CanBase::choose_controlword(Drive& d, int64_t now) {
  switch (d.ds) {
    case DriveState::not_ready:
    case DriveState::switch_on_disabled: d.controlword = kCwShutdown; break;
    case DriveState::ready_to_switch_on: d.controlword = kCwSwitchOn; break;
    case DriveState::switched_on:
      d.controlword = (d.step == DriveStep::ready && want_enabled_) ? kCwEnableOperation : kCwSwitchOn;
      break;
    case DriveState::operation_enabled:
      d.controlword = (d.step == DriveStep::ready && want_enabled_) ? kCwEnableOperation : kCwSwitchOn;
      break;
    case DriveState::quick_stop_active: d.controlword = kCwDisableVoltage; break;
    case DriveState::fault_reaction_active: d.controlword = kCwDisableVoltage; break;
    case DriveState::fault:
      // Fault reset is the rising edge of bit 7: hold 0x80 for one period, then drop it.
      if (d.controlword == kCwFaultReset) {
        d.controlword = kCwDisableVoltage;
      } else if (now - d.last_fault_reset_us >= ms(cfg_.fault_reset_ms)) {
        d.controlword = kCwFaultReset;
        d.last_fault_reset_us = now;
        ++d.fault_resets;
        logf(log_, hal::LogLevel::warning, kTag, "drive %u in fault: fault reset %u", d.node, d.fault_resets);
      } else {
        d.controlword = kCwDisableVoltage;
      }
      break;
    case DriveState::unknown: d.controlword = kCwShutdown; break;
  }
}

void CanBase::on_frame(const CanFrame& f, int64_t now) {
  for (Drive& d : drives_) {
    if (f.id == kSdoTxBase + d.node) {
      uint16_t index = 0;
      uint8_t sub = 0;
      uint32_t code = 0;
      const SdoReply r = decode_sdo_reply(f, index, sub, code);
      if (d.step != DriveStep::configuring) return;
      const SdoWrite& w = d.seq[d.sdo_index];
      if (index != w.index || sub != w.sub) return;  // a late answer to an earlier try
      if (r == SdoReply::abort) {
        char why[96];
        std::snprintf(why, sizeof why, "SDO write 0x%04X:%u aborted with 0x%08X", index, sub, code);
        drive_lost(d, now, why);
        return;
      }
      if (r != SdoReply::ok) return;
      d.sdo_tries = 0;
      if (++d.sdo_index < kConfigWrites) {
        send_sdo(d, now);
      } else {
        d.step = DriveStep::starting;
        d.step_since_us = now;
        bus_->send(nmt(NmtCommand::start, d.node));
      }
      return;
    }
    if (f.id == kHeartbeatBase + d.node) {
      if (f.len < 1) return;
      const auto st = static_cast<NmtState>(f.data[0] & 0x7F);
      if (st == NmtState::boot_up && d.step != DriveStep::configuring && d.step != DriveStep::idle &&
          d.step != DriveStep::lost) {
        drive_lost(d, now, "drive rebooted (boot-up message)");
        return;
      }
      d.heartbeat_seen = true;
      d.last_heartbeat_us = now;
      if (d.step == DriveStep::starting && st == NmtState::operational) {
        d.step = DriveStep::switching_on;
        d.step_since_us = now;
      }
      return;
    }
    if (f.id == kTpdo1Base + d.node) {
      uint16_t sw = 0;
      int32_t vel = 0;
      if (!decode_tpdo1(f, sw, vel)) {
        ++bad_frames_;
        return;
      }
      d.have_status = true;
      d.ds = decode_statusword(sw);
      d.velocity = vel;
      d.last_tpdo_us = now;
      return;
    }
    if (f.id == kEmcyBase + d.node) {
      ++d.emcys;
      const unsigned code = f.len >= 2 ? static_cast<unsigned>(f.data[0] | (f.data[1] << 8)) : 0u;
      logf(log_, hal::LogLevel::warning, kTag, "drive %u: emergency 0x%04X", d.node, code);
      return;
    }
  }
}

void CanBase::step_drive(Drive& d, int64_t now) {
  switch (d.step) {
    case DriveStep::idle: break;
    case DriveStep::configuring:
      if (now >= d.sdo_deadline_us) {
        if (++d.sdo_tries > cfg_.sdo_retries) {
          char why[80];
          std::snprintf(why, sizeof why, "no answer to SDO write 0x%04X:%u", d.seq[d.sdo_index].index,
                        d.seq[d.sdo_index].sub);
          drive_lost(d, now, why);
        } else {
          send_sdo(d, now);
        }
      }
      break;
    case DriveStep::starting:
      if (now - d.step_since_us > ms(cfg_.start_timeout_ms)) drive_lost(d, now, "no operational heartbeat after NMT start");
      break;
    case DriveStep::switching_on:
    case DriveStep::ready:
      if (d.heartbeat_seen && now - d.last_heartbeat_us > ms(cfg_.heartbeat_timeout_ms)) {
        char why[64];
        std::snprintf(why, sizeof why, "heartbeat missing for %d ms", cfg_.heartbeat_timeout_ms);
        drive_lost(d, now, why);
        break;
      }
      if (d.have_status && now - d.last_tpdo_us > ms(cfg_.status_timeout_ms)) {
        char why[64];
        std::snprintf(why, sizeof why, "no status (TPDO) for %d ms", cfg_.status_timeout_ms);
        drive_lost(d, now, why);
        break;
      }
      if (d.step == DriveStep::switching_on) {
        if (d.ds == DriveState::switched_on || d.ds == DriveState::operation_enabled) {
          d.step = DriveStep::ready;
          d.step_since_us = now;
        } else if (now - d.step_since_us > ms(cfg_.connect_timeout_ms)) {
          drive_lost(d, now, "drive does not switch on");
        }
      }
      break;
    case DriveStep::lost:
      if (now - d.step_since_us >= ms(cfg_.reconnect_backoff_ms)) {
        logf(log_, hal::LogLevel::info, kTag, "drive %u: configuring again", d.node);
        start_drive(d, now);
      }
      break;
  }
}

Status CanBase::update(int64_t now) {
  if (!open_) return Errc::disconnected;
  last_now_us_ = now;
  CanFrame f;
  for (int i = 0; i < 64; ++i) {
    auto r = bus_->receive(f);
    if (!r) {
      ++failures_;
      break;
    }
    if (!*r) break;
    on_frame(f, now);
  }
  for (Drive& d : drives_) step_drive(d, now);
  // Wheel targets: only while both drives run with operation enabled.
  const bool run = want_enabled_ && both_enabled();
  if (!run) cmd_v_ = cmd_w_ = 0.0f;
  const double vl = cmd_v_ - cmd_w_ * cfg_.track_m / 2.0, vr = cmd_v_ + cmd_w_ * cfg_.track_m / 2.0;
  drives_[0].target = run ? to_counts(vl, drives_[0].inverted) : 0;
  drives_[1].target = run ? to_counts(vr, drives_[1].inverted) : 0;
  if (now - last_rpdo_us_ >= ms(cfg_.rpdo_period_ms)) {
    last_rpdo_us_ = now;
    for (Drive& d : drives_) {
      if (d.step != DriveStep::switching_on && d.step != DriveStep::ready) continue;
      choose_controlword(d, now);
      bus_->send(rpdo1(d.node, d.controlword, d.target));
    }
  }
  // Odometry from the measured wheel speeds.
  const double ml = to_mps(drives_[0].velocity, drives_[0].inverted), mr = to_mps(drives_[1].velocity, drives_[1].inverted);
  const double v = (ml + mr) / 2.0, w = (mr - ml) / cfg_.track_m;
  if (last_odom_us_ > 0 && now > last_odom_us_) {
    const double dt = static_cast<double>(now - last_odom_us_) / 1e6;
    const double mid = odom_.theta_rad + 0.5 * w * dt;
    odom_.x_m += v * dt * std::cos(mid);
    odom_.y_m += v * dt * std::sin(mid);
    odom_.theta_rad = std::remainder(odom_.theta_rad + w * dt, 2.0 * kPi);
  }
  last_odom_us_ = now;
  odom_.v_mps = static_cast<float>(v);
  odom_.w_radps = static_cast<float>(w);
  odom_.t_us = now;
  const bool lost = drives_[0].step == DriveStep::lost || drives_[1].step == DriveStep::lost;
  return lost ? Status(Errc::disconnected) : Status{};
}

hal::BaseStatus CanBase::status() const {
  hal::BaseStatus st;
  const Drive &l = drives_[0], &r = drives_[1];
  const auto faulty = [](const Drive& d) { return d.ds == DriveState::fault || d.ds == DriveState::fault_reaction_active; };
  if (!open_)
    st.state = hal::BaseState::disconnected;
  else if (l.step == DriveStep::lost || r.step == DriveStep::lost)
    st.state = hal::BaseState::lost;
  else if (faulty(l) || faulty(r))
    st.state = hal::BaseState::fault;
  else if (l.step == DriveStep::ready && r.step == DriveStep::ready)
    st.state = (want_enabled_ && both_enabled()) ? hal::BaseState::enabled : hal::BaseState::connected;
  else
    st.state = hal::BaseState::connecting;
  st.motors_enabled = both_enabled();
  st.failures = failures_;
  st.resyncs = bad_frames_;
  st.last_rx_us = l.last_heartbeat_us < r.last_heartbeat_us ? l.last_heartbeat_us : r.last_heartbeat_us;
  return st;
}

hal::BaseInfo CanBase::info() const {
  hal::BaseInfo b;
  std::snprintf(b.name.data(), b.name.size(), "%s", bus_ ? bus_->describe() : "");
  std::snprintf(b.robot_class.data(), b.robot_class.size(), "CiA402");
  std::snprintf(b.subclass.data(), b.subclass.size(), "left %u right %u", drives_[0].node, drives_[1].node);
  return b;
}

}  // namespace lrnav::can
