// SPDX-License-Identifier: MIT
#include "firmware/commands.h"

namespace lrnav::fw {

int cmd_eval(int, char**) { return not_available("eval", 2); }

}  // namespace lrnav::fw
