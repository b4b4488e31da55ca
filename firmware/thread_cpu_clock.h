// SPDX-License-Identifier: MIT
// hal::Clock on the calling thread's CPU time (CLOCK_THREAD_CPUTIME_ID): the work clock of
// `lrnav sim`. The scheduler measures each task's work with it; time the thread spends
// preempted on a loaded host does not count, so a run is a function of its world and seed,
// not of the machine's load (a 30 ms preemption on the monotonic clock once made the
// scheduler skip perception and changed a 30-minute run). Its resolution is 1 ns on Linux;
// one reading is a system call of ~0.3 us, about 15 per control tick.
#pragma once

#include "hal/clock.h"

namespace lrnav::fw {

class ThreadCpuClock final : public hal::Clock {
 public:
  int64_t now_us() const override;
  // CPU time cannot be slept towards: returns at once (nothing in `lrnav sim` sleeps on it).
  void sleep_until_us(int64_t t_us) override;
};

}  // namespace lrnav::fw
