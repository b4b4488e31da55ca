// SPDX-License-Identifier: MIT
#include "firmware/commands.h"

namespace lrnav::fw {

int cmd_log(int, char**) { return not_available("log", 8); }

}  // namespace lrnav::fw
