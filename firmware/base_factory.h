// SPDX-License-Identifier: MIT
// Builds the hal::Base named by a configuration's port spec: serial:/tcp: -> the Pioneer
// driver (drivers/p3at), can: -> the CiA 402 SocketCAN driver (drivers/can). The returned
// base is not opened yet. Used by `lrnav base` and `lrnav run`.
#pragma once

#include <memory>
#include <string>

#include "core/status.h"
#include "firmware/config.h"
#include "hal/base.h"
#include "hal/log.h"

namespace lrnav::fw {

// On failure err says why (e.g. a malformed port spec).
Result<std::unique_ptr<hal::Base>> make_base(const BaseConfig& cfg, hal::Log& log, std::string* err = nullptr);

// CLOCK_MONOTONIC in microseconds: the time base every base driver's update() expects.
int64_t base_clock_us();

}  // namespace lrnav::fw
