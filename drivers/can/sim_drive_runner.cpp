// SPDX-License-Identifier: MIT
#include "drivers/can/sim_drive_runner.h"

namespace lrnav::can {

void SimDriveRunner::put(const CanFrame& f) {
  if (bus_.send(f)) ++out_;
  else ++send_errors_;
}

Status SimDriveRunner::start(int64_t now_us) {
  const Status s = bus_.open();
  if (!s) return s;
  for (SimDrive* d : drives_) d->power_on(now_us, *this);
  return {};
}

Status SimDriveRunner::poll(int64_t now_us) {
  CanFrame f;
  for (int i = 0; i < 256; ++i) {
    auto r = bus_.receive(f);
    if (!r) return r.status();
    if (!*r) break;
    ++in_;
    for (SimDrive* d : drives_) d->on_frame(f, now_us, *this);
  }
  for (SimDrive* d : drives_) d->step(now_us, *this);
  return {};
}

}  // namespace lrnav::can
