// SPDX-License-Identifier: MIT
// Counts C++ heap allocations in this test binary (operator new is replaced in alloc_counter.cpp).
#pragma once

namespace lrnav::v4l2::testing {
long allocations();
}
