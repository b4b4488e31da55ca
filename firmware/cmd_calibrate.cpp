// SPDX-License-Identifier: MIT
#include "firmware/commands.h"

namespace lrnav::fw {

int cmd_calibrate(int, char**) { return not_available("calibrate", 2); }

}  // namespace lrnav::fw
