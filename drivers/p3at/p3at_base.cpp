// SPDX-License-Identifier: MIT
#include "drivers/p3at/p3at_base.h"

#include <cmath>
#include <cstdio>
#include <cstring>

#include "drivers/p3at/sonar_ring.h"

namespace lrnav::p3at {

namespace {
constexpr const char* kTag = "p3at";
constexpr double kPi = 3.14159265358979323846;

int round_int(double v) { return static_cast<int>(std::lround(v)); }

void copy_str(std::array<char, 32>& dst, const std::array<char, kRobotStringMax>& src) {
  std::snprintf(dst.data(), dst.size(), "%s", src.data());
}
}  // namespace

const char* link_state_name(LinkState s) {
  switch (s) {
    case LinkState::closed: return "closed";
    case LinkState::sync0: return "sync0";
    case LinkState::sync1: return "sync1";
    case LinkState::sync2: return "sync2";
    case LinkState::config: return "config";
    case LinkState::opening: return "opening";
    case LinkState::ready: return "ready";
    case LinkState::stale: return "stale";
    case LinkState::lost: return "lost";
  }
  return "unknown";
}

P3atBase::P3atBase(const P3atConfig& cfg, hal::Log& log) : cfg_(cfg), log_(log), integ_(cfg.distance_unit_mm) {
  if (cfg.port.kind == PortKind::serial)
    transport_ = std::make_unique<SerialTransport>(cfg.port.path.data(), cfg.port.baud);
  else if (cfg.port.kind == PortKind::tcp)
    transport_ = std::make_unique<TcpTransport>(cfg.port.path.data(), cfg.port.port);
}

P3atBase::P3atBase(const P3atConfig& cfg, hal::Log& log, std::unique_ptr<Transport> transport)
    : cfg_(cfg), log_(log), transport_(std::move(transport)), integ_(cfg.distance_unit_mm) {}

P3atBase::~P3atBase() { close(); }

Status P3atBase::send(const Packet& p, int64_t now) {
  if (!transport_ || !transport_->is_open() || p.size == 0) return Errc::bad_state;
  const Status s = transport_->write(p.data(), p.size, 50);
  if (s) last_tx_us_ = now;
  return s;
}

void P3atBase::send_sync(int k, int64_t now) {
  const LinkState next = k == 0 ? LinkState::sync0 : k == 1 ? LinkState::sync1 : LinkState::sync2;
  if (next != state_) {
    tries_ = 0;
    state_ = next;
    state_since_us_ = now;
  }
  send(encode_command(static_cast<Cmd>(k)), now);
  deadline_us_ = now + int64_t{cfg_.sync_timeout_ms} * 1000;
}

void P3atBase::start_attempt(int64_t now) {
  parser_.reset();
  integ_.reset();
  have_sip_ = false;
  motors_on_ = false;
  config_received_ = false;
  cmd_v_ = cmd_w_ = 0.0f;
  sent_vel_ = sent_rvel_ = 0;
  vel_dirty_ = false;
  last_rx_us_ = now;
  if (transport_->is_serial() && cfg_.host_baud != 0) transport_->set_baud(cfg_.port.baud);
  state_ = LinkState::closed;  // force the tries reset in send_sync
  send_sync(0, now);
}

void P3atBase::fail(const char* why) {
  ++failures_;
  logf(log_, hal::LogLevel::warning, kTag, "%s (failure %u)", why, failures_);
}

Status P3atBase::open() {
  if (!transport_) {
    logf(log_, hal::LogLevel::error, kTag, "port kind not served by the Pioneer driver");
    return Errc::invalid_argument;
  }
  int64_t now = monotonic_us();
  last_now_us_ = now;
  Status s = transport_->open();
  if (!s) {
    logf(log_, hal::LogLevel::error, kTag, "cannot open %s: %s (%s)", transport_->describe(), errc_name(s.code),
         s.sys_errno ? std::strerror(s.sys_errno) : "no OS error");
    return s;
  }
  start_attempt(now);
  const int64_t give_up = now + int64_t{cfg_.connect_timeout_ms} * 1000;
  while (now < give_up) {
    // Wait up to 5 ms for input, then run the state machine.
    if (transport_->is_open()) transport_->wait_readable(5);
    now = monotonic_us();
    update(now);
    if (state_ == LinkState::ready) return {};
  }
  ++failures_;
  logf(log_, hal::LogLevel::error, kTag, "no connection to %s within %d ms (stuck in %s after %u failures)",
       transport_->describe(), cfg_.connect_timeout_ms, link_state_name(state_), failures_);
  transport_->close();
  state_ = LinkState::closed;
  return Errc::timeout;
}

void P3atBase::close() {
  if (transport_ && transport_->is_open()) {
    const int64_t now = monotonic_us();
    if (state_ == LinkState::ready || state_ == LinkState::stale) {
      send(encode_command_int(Cmd::vel, 0), now);
      send(encode_command_int(Cmd::rvel, 0), now);
      send(encode_command_int(Cmd::enable, 0), now);
    }
    if (state_ != LinkState::closed) send(encode_command(kClose), now);
    transport_->close();
  }
  state_ = LinkState::closed;
  want_enabled_ = false;
  motors_on_ = false;
  cmd_v_ = cmd_w_ = 0.0f;
}

Status P3atBase::enable_motors(bool on) {
  const int64_t now = last_now_us_;
  if (!on) {
    want_enabled_ = false;
    cmd_v_ = cmd_w_ = 0.0f;
    if (state_ != LinkState::ready && state_ != LinkState::stale) return {};
    send(encode_command_int(Cmd::vel, 0), now);
    send(encode_command_int(Cmd::rvel, 0), now);
    sent_vel_ = sent_rvel_ = 0;
    return send(encode_command_int(Cmd::enable, 0), now);
  }
  if (state_ != LinkState::ready)
    return state_ == LinkState::lost || state_ == LinkState::stale ? Errc::disconnected : Errc::bad_state;
  if (!want_enabled_) enable_wanted_since_us_ = now;
  want_enabled_ = true;
  enable_sent_us_ = now;
  return send(encode_command_int(Cmd::enable, 1), now);
}

Status P3atBase::command_velocity(float v_mps, float w_radps) {
  if (!std::isfinite(v_mps) || !std::isfinite(w_radps)) {
    cmd_v_ = cmd_w_ = 0.0f;
    vel_dirty_ = true;
    return Errc::invalid_argument;
  }
  if (state_ != LinkState::ready || !want_enabled_ || !motors_on_) {
    if (cmd_v_ != 0.0f || cmd_w_ != 0.0f) vel_dirty_ = true;
    cmd_v_ = cmd_w_ = 0.0f;
    if (state_ == LinkState::lost || state_ == LinkState::stale || state_ == LinkState::closed)
      return Errc::disconnected;
    return Errc::bad_state;
  }
  const float vmax = cfg_.max_speed_mps, wmax = cfg_.max_turn_radps;
  cmd_v_ = v_mps > vmax ? vmax : v_mps < -vmax ? -vmax : v_mps;
  cmd_w_ = w_radps > wmax ? wmax : w_radps < -wmax ? -wmax : w_radps;
  const int vel = round_int(cmd_v_ * 1000.0);
  const int rvel = round_int(cmd_w_ * 180.0 / kPi);
  if (vel != sent_vel_ || rvel != sent_rvel_) {
    vel_dirty_ = true;
    send_velocity(last_now_us_);
  }
  return {};
}

void P3atBase::send_velocity(int64_t now) {
  const int vel = round_int(cmd_v_ * 1000.0);
  const int rvel = round_int(cmd_w_ * 180.0 / kPi);
  const Status a = send(encode_command_int(Cmd::vel, vel), now);
  const Status b = send(encode_command_int(Cmd::rvel, rvel), now);
  if (a && b) {
    sent_vel_ = vel;
    sent_rvel_ = rvel;
    vel_dirty_ = false;
    last_vel_tx_us_ = now;
  }
}

void P3atBase::link_lost(int64_t now, const char* why) {
  if (state_ == LinkState::lost || state_ == LinkState::closed) return;
  fail(why);
  cmd_v_ = cmd_w_ = 0.0f;
  if (transport_->is_open()) {  // best effort: a half-broken line may still carry this
    send(encode_command_int(Cmd::vel, 0), now);
    send(encode_command_int(Cmd::rvel, 0), now);
  }
  sent_vel_ = sent_rvel_ = 0;
  motors_on_ = false;
  state_ = LinkState::lost;
  state_since_us_ = now;
}

void P3atBase::go_stale(int64_t now) {
  ++stale_events_;
  char why[80];
  std::snprintf(why, sizeof why, "no packet for %d ms: commanding zero velocity", cfg_.link_timeout_ms);
  fail(why);
  cmd_v_ = cmd_w_ = 0.0f;
  send_velocity(now);  // VEL 0, RVEL 0
  state_ = LinkState::stale;
  state_since_us_ = now;
}

void P3atBase::enter_ready(int64_t now) {
  state_ = LinkState::ready;
  state_since_us_ = now;
  ++connects_;
  if (cfg_.max_accel_mmps2 > 0) send(encode_command_int(Cmd::seta, cfg_.max_accel_mmps2), now);
  send(encode_command_int(Cmd::setv, round_int(cfg_.max_speed_mps * 1000.0)), now);
  send(encode_command_int(Cmd::setrv, round_int(cfg_.max_turn_radps * 180.0 / kPi)), now);
  logf(log_, hal::LogLevel::notice, kTag, "connected to '%s' (%s %s) on %s", robot_.name.data(),
       robot_.robot_class.data(), robot_.subclass.data(), transport_->describe());
  if (want_enabled_) {  // reconnect: ask again; motion waits for the SIP's confirmation
    enable_sent_us_ = now;
    enable_wanted_since_us_ = now;
    send(encode_command_int(Cmd::enable, 1), now);
  }
}

void P3atBase::on_sip(const Sip& s, int64_t now) {
  if (!integ_.update(s.x, s.y, s.th)) {
    ++bad_sips_;
    fail("implausible odometry step in SIP; ignored");
    return;
  }
  const bool was_on = motors_on_;
  sip_ = s;
  have_sip_ = true;
  motors_on_ = s.motors_enabled();
  odom_.x_m = integ_.x_m();
  odom_.y_m = integ_.y_m();
  odom_.theta_rad = integ_.theta_rad();
  odom_.v_mps = static_cast<float>((s.left_vel + s.right_vel) / 2.0 / 1000.0);
  odom_.w_radps = static_cast<float>((s.right_vel - s.left_vel) / 2.0 * cfg_.diff_conv_factor);
  odom_.t_us = now;
  for (size_t i = 0; i < s.sonar_count; ++i) {
    const SonarEntry& e = s.sonars[i];
    if (e.index >= hal::kMaxSonars) continue;  // a ring larger than the P3AT's: not ours
    hal::SonarReading& r = sonars_[e.index];
    r.range_m = static_cast<float>(e.range) / 1000.0f;
    r.t_us = now;
    r.valid = e.range > 0 && e.range < cfg_.no_echo_mm;
  }
  if (was_on && !motors_on_ && want_enabled_) {
    logf(log_, hal::LogLevel::warning, kTag, "controller reports motors disabled (e-stop or fault)");
    cmd_v_ = cmd_w_ = 0.0f;
    enable_wanted_since_us_ = now;
  }
}

void P3atBase::on_packet(const uint8_t* p, size_t n, int64_t now) {
  last_rx_us_ = now;
  const uint8_t type = p[0];
  switch (state_) {
    case LinkState::sync0:
    case LinkState::sync1:
    case LinkState::sync2: {
      const int k = static_cast<int>(state_) - static_cast<int>(LinkState::sync0);
      if (type == k) {
        if (k < 2) {
          send_sync(k + 1, now);
          return;
        }
        decode_sync2(p, n, robot_);
        send(encode_command(kOpen), now);
        if (cfg_.host_baud != 0 && transport_->is_serial() && cfg_.host_baud != cfg_.port.baud) {
          const int code = hostbaud_code(cfg_.host_baud);
          if (code >= 0) {
            send(encode_command_int(Cmd::hostbaud, code), now);
            transport_->set_baud(cfg_.host_baud);
          }
        }
        if (cfg_.request_config) {
          send(encode_command(Cmd::config), now);
          state_ = LinkState::config;
          deadline_us_ = now + int64_t{cfg_.sync_timeout_ms} * 1000 * 2;
        } else {
          state_ = LinkState::opening;
          deadline_us_ = now + 1000000;
        }
        state_since_us_ = now;
        return;
      }
      if (type <= 2) {
        fail("out-of-order SYNC answer; restarting from SYNC0");
        state_ = LinkState::closed;
        send_sync(0, now);
        return;
      }
      // The controller is still open from an earlier client: close it and start again.
      send(encode_command(kClose), now);
      state_ = LinkState::closed;
      send_sync(0, now);
      return;
    }
    case LinkState::config:
      if (type == kConfigPacket) {
        config_received_ = true;
        state_ = LinkState::opening;
        deadline_us_ = now + 1000000;
        return;
      }
      [[fallthrough]];
    case LinkState::opening:
    case LinkState::ready:
    case LinkState::stale: {
      if (!is_standard_sip(type)) return;  // other server packets are not used
      Sip s;
      const SipError e = decode_sip(p, n, s);
      if (e != SipError::ok) {
        ++bad_sips_;
        fail(sip_error_name(e));
        return;
      }
      on_sip(s, now);
      if (state_ == LinkState::opening) enter_ready(now);
      if (state_ == LinkState::stale) {
        logf(log_, hal::LogLevel::info, kTag, "link back after %lld ms",
             static_cast<long long>((now - state_since_us_) / 1000 + cfg_.link_timeout_ms));
        state_ = LinkState::ready;
        state_since_us_ = now;
      }
      return;
    }
    case LinkState::closed:
    case LinkState::lost:
      return;
  }
}

Status P3atBase::update(int64_t now) {
  if (!transport_) return Errc::bad_state;
  last_now_us_ = now;
  if (state_ == LinkState::closed) return Errc::disconnected;
  // Read everything that arrived (bounded).
  if (transport_->is_open()) {
    uint8_t buf[256];
    for (int i = 0; i < 16; ++i) {
      auto r = transport_->read(buf, sizeof buf, 0);
      if (!r) {
        transport_->close();
        link_lost(now, "link closed by the peer");
        break;
      }
      if (*r == 0) break;
      parser_.push(buf, *r);
      while (parser_.next() == PacketParser::Result::packet) on_packet(parser_.payload(), parser_.payload_size(), now);
    }
  }
  switch (state_) {
    case LinkState::sync0:
    case LinkState::sync1:
    case LinkState::sync2:
      if (now >= deadline_us_) {
        if (++tries_ > cfg_.sync_retries) {
          fail("no answer to SYNC; restarting from SYNC0");
          state_ = LinkState::closed;
          send_sync(0, now);
        } else {
          send_sync(static_cast<int>(state_) - static_cast<int>(LinkState::sync0), now);
        }
      }
      break;
    case LinkState::config:
      if (now >= deadline_us_) {
        fail("no configuration packet after CONFIG; continuing without it");
        state_ = LinkState::opening;
        deadline_us_ = now + 1000000;
      }
      break;
    case LinkState::opening:
      if (now >= deadline_us_) link_lost(now, "no SIP after OPEN");
      break;
    case LinkState::ready: {
      if (now - last_rx_us_ > int64_t{cfg_.link_timeout_ms} * 1000) {
        go_stale(now);
        break;
      }
      if (want_enabled_ && !motors_on_ && now - enable_sent_us_ >= int64_t{cfg_.enable_retry_ms} * 1000) {
        enable_sent_us_ = now;
        send(encode_command_int(Cmd::enable, 1), now);
      }
      if (!(want_enabled_ && motors_on_) && (cmd_v_ != 0.0f || cmd_w_ != 0.0f)) {
        cmd_v_ = cmd_w_ = 0.0f;
        vel_dirty_ = true;
      }
      if (vel_dirty_ || ((sent_vel_ != 0 || sent_rvel_ != 0) && now - last_vel_tx_us_ >= int64_t{cfg_.resend_ms} * 1000))
        send_velocity(now);
      if (now - last_tx_us_ >= int64_t{cfg_.pulse_ms} * 1000) {
        if (send(encode_command(kPulse), now)) ++pulses_;
      }
      break;
    }
    case LinkState::stale:
      if (now - last_rx_us_ > int64_t{cfg_.reconnect_after_ms} * 1000) {
        char why[80];
        std::snprintf(why, sizeof why, "no packet for %d ms: reconnecting", cfg_.reconnect_after_ms);
        link_lost(now, why);
        break;
      }
      if (now - last_tx_us_ >= int64_t{cfg_.pulse_ms} * 1000) send(encode_command(kPulse), now);
      break;
    case LinkState::lost:
      if (now - state_since_us_ >= int64_t{cfg_.reconnect_backoff_ms} * 1000) {
        transport_->close();
        const Status s = transport_->open();
        if (!s) {
          state_since_us_ = now;  // try again after another back-off
          ++failures_;
          break;
        }
        logf(log_, hal::LogLevel::info, kTag, "reconnecting to %s", transport_->describe());
        start_attempt(now);
      }
      break;
    case LinkState::closed:
      break;
  }
  return state_ == LinkState::lost || state_ == LinkState::stale ? Status(Errc::disconnected) : Status{};
}

hal::BaseStatus P3atBase::status() const {
  hal::BaseStatus st;
  switch (state_) {
    case LinkState::closed: st.state = hal::BaseState::disconnected; break;
    case LinkState::stale:
    case LinkState::lost: st.state = hal::BaseState::lost; break;
    case LinkState::ready: {
      const int64_t now = last_now_us_;
      if (want_enabled_ && motors_on_)
        st.state = hal::BaseState::enabled;
      else if (want_enabled_ && now - enable_wanted_since_us_ > int64_t{cfg_.enable_fault_ms} * 1000)
        st.state = hal::BaseState::fault;
      else
        st.state = hal::BaseState::connected;
      break;
    }
    default: st.state = hal::BaseState::connecting; break;
  }
  st.motors_enabled = motors_on_ && state_ == LinkState::ready;
  if (have_sip_) {
    st.battery_v = sip_.battery_v();
    st.stall_left = sip_.stall_left;
    st.stall_right = sip_.stall_right;
    // Front bump ring in bits 0-6; bit 7 = any rear bumper pressed.
    st.bumpers = static_cast<uint8_t>((sip_.front_bumpers & 0x7F) | (sip_.rear_bumpers ? 0x80 : 0));
  }
  st.failures = failures_;
  st.resyncs = parser_.resyncs();
  st.last_rx_us = last_rx_us_;
  return st;
}

hal::SonarReading P3atBase::sonar(int index) const {
  if (index < 0 || index >= hal::kMaxSonars) return {};
  return sonars_[static_cast<size_t>(index)];
}

hal::SonarPose P3atBase::sonar_pose(int index) const { return p3at_sonar_pose(index); }

hal::BaseInfo P3atBase::info() const {
  hal::BaseInfo b;
  copy_str(b.name, robot_.name);
  copy_str(b.robot_class, robot_.robot_class);
  copy_str(b.subclass, robot_.subclass);
  return b;
}

}  // namespace lrnav::p3at
