// SPDX-License-Identifier: MIT
// Time as the controller sees it: monotonic microseconds. The core never reads a clock;
// the firmware reads this one and hands the value in.
#pragma once

#include <cstdint>

namespace lrnav::hal {

class Clock {
 public:
  virtual ~Clock() = default;
  virtual int64_t now_us() const = 0;
  virtual void sleep_until_us(int64_t t_us) = 0;
};

// A clock that moves only when told: simulation and deterministic tests.
class ManualClock final : public Clock {
 public:
  int64_t now_us() const override { return t_us_; }
  void sleep_until_us(int64_t t_us) override { if (t_us > t_us_) t_us_ = t_us; }
  void advance_us(int64_t d) { t_us_ += d; }
  void set_us(int64_t t) { t_us_ = t; }

 private:
  int64_t t_us_ = 0;
};

}  // namespace lrnav::hal
