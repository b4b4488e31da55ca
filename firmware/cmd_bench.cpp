// SPDX-License-Identifier: MIT
#include "firmware/commands.h"

namespace lrnav::fw {

int cmd_bench(int, char**) { return not_available("bench", 7); }

}  // namespace lrnav::fw
