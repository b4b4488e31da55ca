// SPDX-License-Identifier: MIT
#include "firmware/commands.h"

namespace lrnav::fw {

int cmd_camera(int, char**) { return not_available("camera", 5); }

}  // namespace lrnav::fw
