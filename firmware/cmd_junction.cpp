// SPDX-License-Identifier: MIT
#include "firmware/commands.h"

namespace lrnav::fw {

int cmd_junction(int, char**) { return not_available("junction", 3); }

}  // namespace lrnav::fw
