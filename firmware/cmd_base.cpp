// SPDX-License-Identifier: MIT
#include "firmware/commands.h"

namespace lrnav::fw {

int cmd_base(int, char**) { return not_available("base", 6); }

}  // namespace lrnav::fw
