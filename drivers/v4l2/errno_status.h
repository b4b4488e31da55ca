// SPDX-License-Identifier: MIT
// An OS errno as an lrnav Status: the code says what kind of failure it is, sys_errno keeps
// the number for the log. ENODEV/ENXIO/ENOENT mean the device is not (or no longer) there.
#pragma once

#include "core/status.h"

namespace lrnav::v4l2 {

Status status_from_errno(int err);

// "No such device (ENODEV)"-style text for a Status: strerror of sys_errno, else errc_name.
const char* status_text(Status s);

}  // namespace lrnav::v4l2
