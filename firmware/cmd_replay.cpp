// SPDX-License-Identifier: MIT
#include "firmware/commands.h"

namespace lrnav::fw {

int cmd_replay(int, char**) { return not_available("replay", 2); }

}  // namespace lrnav::fw
