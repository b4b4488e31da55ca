// SPDX-License-Identifier: MIT
#include "tests/explore/alloc_counter.h"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<bool> g_on{false};
std::atomic<long> g_n{0};
}  // namespace

namespace lrnav::test {
void count_allocations(bool on) {
  if (on) g_n = 0;
  g_on = on;
}
long allocations() { return g_n.load(); }
}  // namespace lrnav::test

void* operator new(std::size_t n) {
  if (g_on.load(std::memory_order_relaxed)) g_n.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
