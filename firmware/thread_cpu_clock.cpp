// SPDX-License-Identifier: MIT
#include "firmware/thread_cpu_clock.h"

#include <ctime>

namespace lrnav::fw {

int64_t ThreadCpuClock::now_us() const {
  timespec ts{};
  if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) != 0) return 0;  // cannot fail on Linux
  return static_cast<int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

void ThreadCpuClock::sleep_until_us(int64_t) {}

}  // namespace lrnav::fw
