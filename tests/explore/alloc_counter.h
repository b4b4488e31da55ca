// SPDX-License-Identifier: MIT
// Counts global operator new calls while enabled (tests of "no heap after start-up").
#pragma once

namespace lrnav::test {
void count_allocations(bool on);
long allocations();  // since the last count_allocations(true)
}  // namespace lrnav::test
