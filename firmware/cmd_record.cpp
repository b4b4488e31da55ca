// SPDX-License-Identifier: MIT
#include "firmware/commands.h"

namespace lrnav::fw {

int cmd_record(int, char**) { return not_available("record", 5); }

}  // namespace lrnav::fw
