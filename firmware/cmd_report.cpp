// SPDX-License-Identifier: MIT
#include "firmware/commands.h"

namespace lrnav::fw {

int cmd_report(int, char**) { return not_available("report", 9); }

}  // namespace lrnav::fw
