// SPDX-License-Identifier: MIT
// A cooperative scheduler over a constant task table (the control loop of section 8.3: the
// robot runs perception, the exploration state machine and the base I/O in one thread).
//
// Each task has a name, a rate, a time budget in microseconds and a priority (0 runs first).
// tick() is handed the control time of the tick and a TimeSource; it runs, in priority order,
// every task whose period has come, measuring each run with the TimeSource (the firmware's
// clock: the core never reads one). A task whose budget does not fit in the time left in the
// tick is skipped and stays due for the next tick, except a task marked never_skip (the motion
// watchdog), which always runs. Per-task statistics live in fixed storage:
//   count   runs so far
//   min/mean/max  elapsed microseconds per run (mean = total / count)
//   overruns  runs that took longer than the task's budget
//   slips     periods missed entirely (the task ran more than one period late)
//   skips     times the task was due but its budget did not fit in the time left
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "core/status.h"

namespace lrnav::sched {

// Where elapsed time comes from. The firmware adapts its hal::Clock (or a CPU clock) to this.
class TimeSource {
 public:
  virtual ~TimeSource() = default;
  virtual int64_t now_us() const = 0;
};

// A task: a plain function with a context pointer (no std::function, no allocation).
// now_us is the control time of the tick that runs it.
using TaskFn = void (*)(void* ctx, int64_t now_us);

struct TaskSpec {
  const char* name = "";
  TaskFn fn = nullptr;
  void* ctx = nullptr;
  float rate_hz = 0.0f;     // 0: every tick
  uint32_t budget_us = 0;   // expected worst case per run
  uint8_t priority = 0;     // 0 runs first; ties keep table order
  bool never_skip = false;  // runs even when its budget does not fit (motion watchdog)
};

struct TaskStats {
  uint32_t count = 0;
  uint32_t min_us = 0;
  uint32_t max_us = 0;
  uint64_t total_us = 0;
  uint32_t last_us = 0;
  uint32_t overruns = 0;
  uint32_t slips = 0;
  uint32_t skips = 0;
  int64_t last_run_us = 0;  // control time of the last run; 0 = never
  [[nodiscard]] float mean_us() const {
    return count == 0 ? 0.0f : static_cast<float>(static_cast<double>(total_us) / count);
  }
};

struct TickStats {
  uint32_t ticks = 0;
  uint32_t overruns = 0;     // ticks whose work exceeded the tick budget
  uint32_t max_us = 0;       // longest tick (work only)
  uint64_t total_us = 0;
  uint32_t last_us = 0;
  uint32_t last_ran = 0;     // tasks run in the last tick
  uint32_t last_skipped = 0; // tasks skipped in the last tick
  [[nodiscard]] float mean_us() const {
    return ticks == 0 ? 0.0f : static_cast<float>(static_cast<double>(total_us) / ticks);
  }
};

inline constexpr int kMaxTasks = 16;

class Scheduler {
 public:
  Scheduler() = default;

  // Takes a copy of the table (at most kMaxTasks entries). Errc::invalid_argument names the
  // problem through bad_task(): a null function, a negative or non-finite rate, a zero budget,
  // or too many tasks. tick_budget_us is the work allowed per tick (e.g. 30000 at 30 Hz).
  Status init(const TaskSpec* tasks, int n, uint32_t tick_budget_us);
  // Index of the task init() rejected (-1: the count or tick budget was wrong), and why.
  [[nodiscard]] int bad_task() const { return bad_task_; }
  [[nodiscard]] const char* bad_reason() const { return bad_reason_; }

  // Runs the due tasks. now_us: control time of this tick (rates and due times use it).
  // clock: measures the work (time left in the tick, per-task elapsed time).
  void tick(int64_t now_us, const TimeSource& clock);

  // Control time at which the next task falls due (for the loop to sleep until).
  [[nodiscard]] int64_t next_due_us() const;

  [[nodiscard]] int size() const { return n_; }
  [[nodiscard]] const TaskSpec& task(int i) const { return tasks_[static_cast<size_t>(i)]; }
  [[nodiscard]] const TaskStats& stats(int i) const { return stats_[static_cast<size_t>(i)]; }
  [[nodiscard]] const TickStats& tick_stats() const { return tick_stats_; }
  [[nodiscard]] uint32_t tick_budget_us() const { return tick_budget_us_; }
  // Index of a task by name, -1 if none.
  [[nodiscard]] int find(const char* name) const;
  void reset_stats();

 private:
  std::array<TaskSpec, kMaxTasks> tasks_{};
  std::array<TaskStats, kMaxTasks> stats_{};
  std::array<int64_t, kMaxTasks> period_us_{};
  std::array<int64_t, kMaxTasks> next_due_us_{};
  std::array<uint8_t, kMaxTasks> order_{};  // task indices by priority
  std::array<bool, kMaxTasks> started_{};
  TickStats tick_stats_{};
  uint32_t tick_budget_us_ = 0;
  int n_ = 0;
  int bad_task_ = -1;
  const char* bad_reason_ = "";
};

static_assert(sizeof(Scheduler) < 4096, "the scheduler keeps its state in fixed storage");

}  // namespace lrnav::sched
