// SPDX-License-Identifier: MIT
// hal::Clock on CLOCK_MONOTONIC: the clock V4L2 stamps buffers with
// (V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC), so frame times and controller times agree.
#pragma once

#include "hal/clock.h"

namespace lrnav::v4l2 {

class MonotonicClock final : public hal::Clock {
 public:
  int64_t now_us() const override;
  void sleep_until_us(int64_t t_us) override;
};

}  // namespace lrnav::v4l2
