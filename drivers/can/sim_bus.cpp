// SPDX-License-Identifier: MIT
#include "drivers/can/sim_bus.h"

namespace lrnav::can {

SimCanBus::SimCanBus(SimDrive& left, SimDrive& right, hal::Clock& clock, hal::ManualClock* manual)
    : drives_{&left, &right}, clock_(clock), manual_(manual) {}

Status SimCanBus::open() {
  open_ = true;
  if (!powered_) {
    powered_ = true;
    for (SimDrive* d : drives_) d->power_on(clock_.now_us(), *this);
  }
  return {};
}

void SimCanBus::record(const CanFrame& f) {
  traffic_[traffic_n_ % kTraffic] = f;
  ++traffic_n_;
  ++id_counts_[f.id & 0x7FF];
}

const CanFrame& SimCanBus::traffic(size_t i) const {
  const size_t first = traffic_n_ < kTraffic ? 0 : traffic_n_ - kTraffic;
  return traffic_[(first + i) % kTraffic];
}

uint32_t SimCanBus::frames_with_id(uint32_t id) const { return id_counts_[id & 0x7FF]; }

void SimCanBus::put(const CanFrame& f) {
  if (bus_off_) return;
  record(f);
  if (rx_n_ == kQueue) {  // the host's receive queue overflows: oldest lost
    rx_head_ = (rx_head_ + 1) % kQueue;
    --rx_n_;
  }
  rx_[(rx_head_ + rx_n_) % kQueue] = f;
  ++rx_n_;
}

void SimCanBus::advance() {
  const int64_t now = clock_.now_us();
  for (SimDrive* d : drives_) d->step(now, *this);
}

Status SimCanBus::send(const CanFrame& f) {
  if (!open_) return Errc::bad_state;
  if (bus_off_) return {};
  record(f);
  const int64_t now = clock_.now_us();
  for (SimDrive* d : drives_) d->on_frame(f, now, *this);
  return {};
}

Result<bool> SimCanBus::receive(CanFrame& f) {
  if (!open_) return Errc::bad_state;
  advance();
  if (rx_n_ == 0) return false;
  f = rx_[rx_head_];
  rx_head_ = (rx_head_ + 1) % kQueue;
  --rx_n_;
  return true;
}

void SimCanBus::wait(int timeout_ms) {
  if (manual_) manual_->advance_us(int64_t{timeout_ms} * 1000);
  advance();
}

}  // namespace lrnav::can
