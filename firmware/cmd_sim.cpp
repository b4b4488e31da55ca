// SPDX-License-Identifier: MIT
#include "firmware/commands.h"

namespace lrnav::fw {

int cmd_sim(int, char**) { return not_available("sim", 4); }

}  // namespace lrnav::fw
