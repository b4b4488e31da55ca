// SPDX-License-Identifier: MIT
#include "firmware/commands.h"

namespace lrnav::fw {

int cmd_run(int, char**) { return not_available("run", 6); }

}  // namespace lrnav::fw
