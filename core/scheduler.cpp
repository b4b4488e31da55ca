// SPDX-License-Identifier: MIT
#include "core/scheduler.h"

#include <cmath>
#include <cstring>

namespace lrnav::sched {

Status Scheduler::init(const TaskSpec* tasks, int n, uint32_t tick_budget_us) {
  n_ = 0;
  bad_task_ = -1;
  if (tasks == nullptr || n <= 0 || n > kMaxTasks) {
    bad_reason_ = "task count must be 1..16";
    return Errc::invalid_argument;
  }
  if (tick_budget_us == 0) {
    bad_reason_ = "tick budget must be positive";
    return Errc::invalid_argument;
  }
  for (int i = 0; i < n; ++i) {
    const TaskSpec& t = tasks[i];
    const char* why = nullptr;
    if (t.fn == nullptr) why = "task has no function";
    else if (t.name == nullptr || t.name[0] == '\0') why = "task has no name";
    else if (!std::isfinite(t.rate_hz) || t.rate_hz < 0.0f) why = "rate must be finite and >= 0";
    else if (t.rate_hz > 1.0e6f) why = "rate above 1 MHz";
    else if (t.budget_us == 0) why = "budget must be positive";
    else if (t.budget_us > tick_budget_us && !t.never_skip)
      why = "budget larger than the tick budget: the task could never run";
    if (why != nullptr) {
      bad_task_ = i;
      bad_reason_ = why;
      return Errc::invalid_argument;
    }
  }
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<size_t>(i);
    tasks_[k] = tasks[i];
    period_us_[k] = tasks[i].rate_hz > 0.0f
                        ? static_cast<int64_t>(std::llround(1.0e6 / static_cast<double>(tasks[i].rate_hz)))
                        : 0;
    next_due_us_[k] = 0;
    started_[k] = false;
    order_[k] = static_cast<uint8_t>(i);
  }
  // Stable insertion sort by priority (n <= 16).
  for (int i = 1; i < n; ++i) {
    const uint8_t idx = order_[static_cast<size_t>(i)];
    int j = i - 1;
    while (j >= 0 && tasks_[order_[static_cast<size_t>(j)]].priority > tasks_[idx].priority) {
      order_[static_cast<size_t>(j + 1)] = order_[static_cast<size_t>(j)];
      --j;
    }
    order_[static_cast<size_t>(j + 1)] = idx;
  }
  n_ = n;
  tick_budget_us_ = tick_budget_us;
  reset_stats();
  return {};
}

void Scheduler::reset_stats() {
  for (auto& s : stats_) s = TaskStats{};
  tick_stats_ = TickStats{};
}

int Scheduler::find(const char* name) const {
  if (name == nullptr) return -1;
  for (int i = 0; i < n_; ++i)
    if (std::strcmp(tasks_[static_cast<size_t>(i)].name, name) == 0) return i;
  return -1;
}

static uint32_t clamp_us(int64_t d) {
  if (d < 0) return 0;
  if (d > static_cast<int64_t>(UINT32_MAX)) return UINT32_MAX;
  return static_cast<uint32_t>(d);
}

void Scheduler::tick(int64_t now_us, const TimeSource& clock) {
  if (n_ == 0) return;
  const int64_t tick_start = clock.now_us();
  uint32_t ran = 0, skipped = 0;
  for (int o = 0; o < n_; ++o) {
    const size_t i = order_[static_cast<size_t>(o)];
    const TaskSpec& t = tasks_[i];
    TaskStats& s = stats_[i];
    const bool due = !started_[i] || now_us >= next_due_us_[i];
    if (!due) continue;
    const int64_t used = clock.now_us() - tick_start;
    const int64_t left = static_cast<int64_t>(tick_budget_us_) - used;
    if (!t.never_skip && static_cast<int64_t>(t.budget_us) > left) {
      ++s.skips;
      ++skipped;
      continue;  // stays due: tried again next tick
    }
    const int64_t t0 = clock.now_us();
    t.fn(t.ctx, now_us);
    const uint32_t el = clamp_us(clock.now_us() - t0);
    ++ran;
    if (s.count == 0 || el < s.min_us) s.min_us = el;
    if (el > s.max_us) s.max_us = el;
    ++s.count;
    s.total_us += el;
    s.last_us = el;
    if (el > t.budget_us) ++s.overruns;
    s.last_run_us = now_us;
    // Next due time keeps the phase; a run more than one period late counts a slip and
    // restarts the phase at now (no burst of catch-up runs).
    if (!started_[i]) {
      started_[i] = true;
      next_due_us_[i] = now_us + period_us_[i];
    } else {
      next_due_us_[i] += period_us_[i];
      if (period_us_[i] > 0 && next_due_us_[i] <= now_us) {
        ++s.slips;
        next_due_us_[i] = now_us + period_us_[i];
      }
    }
    if (period_us_[i] == 0) next_due_us_[i] = now_us;  // every tick
  }
  const uint32_t work = clamp_us(clock.now_us() - tick_start);
  ++tick_stats_.ticks;
  tick_stats_.total_us += work;
  tick_stats_.last_us = work;
  if (work > tick_stats_.max_us) tick_stats_.max_us = work;
  if (work > tick_budget_us_) ++tick_stats_.overruns;
  tick_stats_.last_ran = ran;
  tick_stats_.last_skipped = skipped;
}

int64_t Scheduler::next_due_us() const {
  int64_t best = INT64_MAX;
  for (int k = 0; k < n_; ++k) {
    const size_t i = static_cast<size_t>(k);
    if (period_us_[i] == 0) continue;  // every-tick tasks follow the others
    const int64_t d = started_[i] ? next_due_us_[i] : 0;
    if (d < best) best = d;
  }
  return best;
}

}  // namespace lrnav::sched
