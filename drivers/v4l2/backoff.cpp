// SPDX-License-Identifier: MIT
#include "drivers/v4l2/backoff.h"

namespace lrnav::v4l2 {

int64_t Backoff::next_delay_us() {
  const int64_t d = next_us_ == 0 ? initial_us_ : next_us_;
  const int64_t doubled = d > max_us_ / 2 ? max_us_ : 2 * d;
  next_us_ = doubled < max_us_ ? doubled : max_us_;
  return d < max_us_ ? d : max_us_;
}

}  // namespace lrnav::v4l2
