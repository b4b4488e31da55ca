// SPDX-License-Identifier: MIT
#include "firmware/commands.h"

namespace lrnav::fw {

int cmd_check_config(int, char**) { return not_available("check-config", 6); }

}  // namespace lrnav::fw
