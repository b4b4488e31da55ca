// SPDX-License-Identifier: MIT
// Exponential backoff for reopening a device that disappeared: initial, 2x, 4x... capped.
#pragma once

#include <cstdint>

namespace lrnav::v4l2 {

class Backoff {
 public:
  Backoff(int64_t initial_us, int64_t max_us) : initial_us_(initial_us > 0 ? initial_us : 1), max_us_(max_us) {}
  void reset() { next_us_ = 0; }
  // The delay before the next attempt; each call doubles the following one up to the cap.
  int64_t next_delay_us();

 private:
  int64_t initial_us_;
  int64_t max_us_;
  int64_t next_us_ = 0;
};

}  // namespace lrnav::v4l2
