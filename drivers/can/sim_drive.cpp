// SPDX-License-Identifier: MIT
#include "drivers/can/sim_drive.h"

#include <cmath>

namespace lrnav::can {

SimDrive::SimDrive(uint8_t node, double accel_counts_s2)
    : node_(node), accel_(accel_counts_s2), rpdo_cob_(0x80000000u | (kRpdo1Base + node)),
      tpdo_cob_(0x80000000u | (kTpdo1Base + node)) {}

bool SimDrive::mapping_ok() const {
  return rpdo_map_n_ == 2 && rpdo_map_[0] == 0x60400010u && rpdo_map_[1] == 0x60FF0020u && tpdo_map_n_ == 2 &&
         tpdo_map_[0] == 0x60410010u && tpdo_map_[1] == 0x606C0020u;
}

void SimDrive::power_on(int64_t now, FrameSink& out) {
  nmt_ = NmtState::pre_operational;
  ds_ = DriveState::switch_on_disabled;
  velocity_ = 0.0;
  target_ = 0;
  mode_ = 0;
  heartbeat_ms_ = 0;
  rpdo_cob_ = 0x80000000u | (kRpdo1Base + node_);
  tpdo_cob_ = 0x80000000u | (kTpdo1Base + node_);
  rpdo_map_n_ = tpdo_map_n_ = 0;
  last_step_us_ = now;
  if (!silent_) out.put(heartbeat(node_, NmtState::boot_up));
}

void SimDrive::inject_fault(int64_t, FrameSink& out) {
  ds_ = DriveState::fault;
  target_ = 0;
  if (!silent_) out.put(emcy(node_, 0x2310, 0x03));  // continuous over-current
}

void SimDrive::apply_controlword(uint16_t cw) {
  const bool reset_edge = (cw & 0x80) && !(last_cw_ & 0x80);
  last_cw_ = cw;
  if (ds_ == DriveState::fault) {
    if (reset_edge) ds_ = DriveState::switch_on_disabled;
    return;
  }
  if (cw & 0x80) return;
  const bool disable_voltage = (cw & 0x02) == 0;
  const bool quick_stop = (cw & 0x06) == 0x02;
  const bool shutdown = (cw & 0x07) == 0x06;
  const bool switch_on = (cw & 0x0F) == 0x07;
  const bool enable_op = (cw & 0x0F) == 0x0F;
  switch (ds_) {
    case DriveState::switch_on_disabled:
      if (shutdown) ds_ = DriveState::ready_to_switch_on;
      break;
    case DriveState::ready_to_switch_on:
      if (disable_voltage || quick_stop) ds_ = DriveState::switch_on_disabled;
      else if (switch_on) ds_ = DriveState::switched_on;
      else if (enable_op) ds_ = DriveState::operation_enabled;
      break;
    case DriveState::switched_on:
      if (disable_voltage || quick_stop) ds_ = DriveState::switch_on_disabled;
      else if (shutdown) ds_ = DriveState::ready_to_switch_on;
      else if (enable_op) ds_ = DriveState::operation_enabled;
      break;
    case DriveState::operation_enabled:
      if (disable_voltage) ds_ = DriveState::switch_on_disabled;
      else if (quick_stop) ds_ = DriveState::quick_stop_active;
      else if (shutdown) ds_ = DriveState::ready_to_switch_on;
      else if (switch_on) ds_ = DriveState::switched_on;
      break;
    case DriveState::quick_stop_active:
      if (disable_voltage) ds_ = DriveState::switch_on_disabled;
      break;
    default: break;
  }
}

void SimDrive::sdo(const CanFrame& f, FrameSink& out) {
  SdoRequest r;
  if (!decode_sdo_download(f, r)) {
    out.put(sdo_abort(node_, static_cast<uint16_t>(f.data[1] | (f.data[2] << 8)), f.data[3], 0x05040001u));
    return;
  }
  ++sdo_writes_;
  const auto ok = [&] { out.put(sdo_download_ok(node_, r.index, r.sub)); };
  const auto abort = [&](uint32_t code) { out.put(sdo_abort(node_, r.index, r.sub, code)); };
  if (r.index == abort_index_ && abort_index_ != 0) return abort(0x08000000u);  // general error
  const bool pre_op = nmt_ == NmtState::pre_operational;
  switch (r.index) {
    case kModesOfOperation:
      mode_ = static_cast<int8_t>(r.value);
      return ok();
    case kProducerHeartbeat:
      heartbeat_ms_ = static_cast<uint16_t>(r.value);
      return ok();
    case 0x1400:
      if (r.sub == 1) rpdo_cob_ = r.value;
      return ok();  // sub 2 (transmission type) accepted
    case 0x1800:
      if (r.sub == 1) tpdo_cob_ = r.value;
      else if (r.sub == 2) tpdo_type_ = static_cast<uint8_t>(r.value);
      else if (r.sub == 5) tpdo_event_ms_ = static_cast<uint16_t>(r.value);
      return ok();
    case 0x1600:
    case 0x1A00: {
      const bool rx = r.index == 0x1600;
      const uint32_t cob = rx ? rpdo_cob_ : tpdo_cob_;
      if (!(cob & 0x80000000u) || !pre_op) return abort(0x08000022u);  // PDO must be off
      auto& map = rx ? rpdo_map_ : tpdo_map_;
      auto& n = rx ? rpdo_map_n_ : tpdo_map_n_;
      if (r.sub == 0) {
        if (r.value > 2) return abort(0x06040042u);  // would exceed PDO length
        n = static_cast<uint8_t>(r.value);
        return ok();
      }
      if (r.sub > 2) return abort(0x06090011u);  // sub-index does not exist
      map[r.sub - 1u] = r.value;
      return ok();
    }
    default: return abort(0x06020000u);  // object does not exist
  }
}

void SimDrive::on_frame(const CanFrame& f, int64_t now, FrameSink& out) {
  if (silent_) return;
  if (f.id == kNmtId && f.len >= 2 && (f.data[1] == 0 || f.data[1] == node_)) {
    switch (static_cast<NmtCommand>(f.data[0])) {
      case NmtCommand::start: nmt_ = NmtState::operational; break;
      case NmtCommand::stop: nmt_ = NmtState::stopped; break;
      case NmtCommand::pre_operational: nmt_ = NmtState::pre_operational; break;
      case NmtCommand::reset_node:
      case NmtCommand::reset_comm: power_on(now, out); break;
    }
    if (nmt_ != NmtState::operational) target_ = 0;
    return;
  }
  if (f.id == kSdoRxBase + node_ && f.len == 8 && nmt_ != NmtState::stopped) return sdo(f, out);
  if (f.id == (rpdo_cob_ & 0x7FF) && !(rpdo_cob_ & 0x80000000u) && nmt_ == NmtState::operational && mapping_ok()) {
    uint16_t cw = 0;
    int32_t tv = 0;
    if (!decode_rpdo1(f, cw, tv)) return;
    ++rpdos_;
    apply_controlword(cw);
    target_ = tv;
  }
}

void SimDrive::step(int64_t now, FrameSink& out) {
  if (last_step_us_ < 0) last_step_us_ = now;
  const double dt = static_cast<double>(now - last_step_us_) / 1e6;
  last_step_us_ = now;
  const bool drive = ds_ == DriveState::operation_enabled && mode_ == kProfileVelocityMode;
  const double want = drive ? static_cast<double>(target_) : 0.0;
  const double dv = accel_ * dt;
  velocity_ = velocity_ < want ? std::fmin(want, velocity_ + dv) : std::fmax(want, velocity_ - dv);
  if (ds_ != DriveState::operation_enabled && ds_ != DriveState::quick_stop_active && ds_ != DriveState::fault)
    velocity_ = 0.0;  // no torque: the wheel stops (a simplification)
  if (silent_ || nmt_ == NmtState::boot_up) return;
  if (heartbeat_ms_ > 0 && now >= next_heartbeat_us_) {
    out.put(heartbeat(node_, nmt_));
    next_heartbeat_us_ = now + int64_t{heartbeat_ms_} * 1000;
  }
  if (nmt_ == NmtState::operational && !(tpdo_cob_ & 0x80000000u) && mapping_ok() && tpdo_event_ms_ > 0 &&
      now >= next_tpdo_us_) {
    CanFrame t = tpdo1(node_, encode_statusword(ds_), static_cast<int32_t>(std::lround(velocity_)));
    t.id = tpdo_cob_ & 0x7FF;
    out.put(t);
    next_tpdo_us_ = now + int64_t{tpdo_event_ms_} * 1000;
  }
}

}  // namespace lrnav::can
