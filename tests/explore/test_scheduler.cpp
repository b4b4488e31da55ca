// SPDX-License-Identifier: MIT
// The cooperative scheduler under a manual clock: rates, priorities, budget skips, the
// never-skipped watchdog, overruns and slips, and the statistics.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/scheduler.h"

namespace {

using namespace lrnav::sched;

// A clock that tasks advance by their simulated cost.
class FakeTime final : public TimeSource {
 public:
  int64_t now_us() const override { return t; }
  int64_t t = 0;
};

struct Probe {
  FakeTime* clock = nullptr;
  int64_t cost_us = 0;
  std::vector<std::string>* trace = nullptr;
  const char* name = "";
  int runs = 0;
  int64_t last_now = -1;
};

void work(void* ctx, int64_t now_us) {
  auto* p = static_cast<Probe*>(ctx);
  p->clock->t += p->cost_us;
  ++p->runs;
  p->last_now = now_us;
  if (p->trace) p->trace->push_back(p->name);
}

TEST(Scheduler, RejectsBadTablesByName) {
  Scheduler s;
  Probe p;
  TaskSpec bad_fn[] = {{"a", nullptr, &p, 10.0f, 100, 0, false}};
  EXPECT_EQ(s.init(bad_fn, 1, 1000).code, lrnav::Errc::invalid_argument);
  EXPECT_EQ(s.bad_task(), 0);
  EXPECT_STREQ(s.bad_reason(), "task has no function");
  TaskSpec bad_rate[] = {{"a", work, &p, 10.0f, 100, 0, false}, {"b", work, &p, -1.0f, 100, 0, false}};
  EXPECT_FALSE(s.init(bad_rate, 2, 1000).ok());
  EXPECT_EQ(s.bad_task(), 1);
  EXPECT_STREQ(s.bad_reason(), "rate must be finite and >= 0");
  TaskSpec zero_budget[] = {{"a", work, &p, 10.0f, 0, 0, false}};
  EXPECT_FALSE(s.init(zero_budget, 1, 1000).ok());
  EXPECT_STREQ(s.bad_reason(), "budget must be positive");
  TaskSpec too_big[] = {{"a", work, &p, 10.0f, 5000, 0, false}};
  EXPECT_FALSE(s.init(too_big, 1, 1000).ok());
  EXPECT_FALSE(s.init(too_big, 0, 1000).ok());
  EXPECT_EQ(s.bad_task(), -1);
  TaskSpec ok[] = {{"a", work, &p, 10.0f, 100, 0, false}};
  EXPECT_FALSE(s.init(ok, 1, 0).ok());
  EXPECT_STREQ(s.bad_reason(), "tick budget must be positive");
  EXPECT_TRUE(s.init(ok, 1, 1000).ok());
  TaskSpec many[kMaxTasks + 1];
  for (auto& t : many) t = {"t", work, &p, 1.0f, 10, 0, false};
  EXPECT_FALSE(s.init(many, kMaxTasks + 1, 1000).ok());
}

TEST(Scheduler, RunsByRateAndPriority) {
  FakeTime clk;
  std::vector<std::string> trace;
  Probe fast{&clk, 100, &trace, "fast"}, slow{&clk, 100, &trace, "slow"}, every{&clk, 10, &trace, "every"};
  const TaskSpec table[] = {
      {"slow", work, &slow, 10.0f, 500, 5, false},
      {"fast", work, &fast, 100.0f, 500, 1, false},
      {"every", work, &every, 0.0f, 50, 9, false},
  };
  Scheduler s;
  ASSERT_TRUE(s.init(table, 3, 5000).ok());
  // First tick: everything due, in priority order.
  s.tick(0, clk);
  EXPECT_EQ(trace, (std::vector<std::string>{"fast", "slow", "every"}));
  // 100 ticks at 1 kHz over 0.1 s: fast every 10 ms, slow every 100 ms.
  for (int64_t t = 1000; t < 100000; t += 1000) s.tick(t, clk);
  EXPECT_EQ(fast.runs, 10);
  EXPECT_EQ(slow.runs, 1);
  EXPECT_EQ(every.runs, 100);
  s.tick(100000, clk);
  EXPECT_EQ(slow.runs, 2);
  EXPECT_EQ(slow.last_now, 100000);
  EXPECT_EQ(s.next_due_us(), 110000);
  const TaskStats& fs = s.stats(s.find("fast"));
  EXPECT_EQ(fs.count, 11u);
  EXPECT_EQ(fs.min_us, 100u);
  EXPECT_EQ(fs.max_us, 100u);
  EXPECT_FLOAT_EQ(fs.mean_us(), 100.0f);
  EXPECT_EQ(fs.overruns, 0u);
  EXPECT_EQ(fs.slips, 0u);
  EXPECT_EQ(s.find("nope"), -1);
}

TEST(Scheduler, SkipsATaskWhoseBudgetDoesNotFitAndRunsItNextTick) {
  FakeTime clk;
  std::vector<std::string> trace;
  Probe hog{&clk, 0, &trace, "hog"}, late{&clk, 100, &trace, "late"};
  const TaskSpec table[] = {
      {"hog", work, &hog, 0.0f, 900, 0, false},
      {"late", work, &late, 10.0f, 300, 1, false},
  };
  Scheduler s;
  ASSERT_TRUE(s.init(table, 2, 1000).ok());
  hog.cost_us = 800;  // leaves 200 us: the 300 us task does not fit
  s.tick(0, clk);
  EXPECT_EQ(late.runs, 0);
  EXPECT_EQ(s.stats(1).skips, 1u);
  EXPECT_EQ(s.tick_stats().last_skipped, 1u);
  hog.cost_us = 100;  // now it fits, and it is still due
  s.tick(1000, clk);
  EXPECT_EQ(late.runs, 1);
  EXPECT_EQ(s.stats(1).skips, 1u);
  EXPECT_EQ(s.tick_stats().last_skipped, 0u);
  // Budget exactly equal to the time left fits.
  hog.cost_us = 700;
  s.tick(101000, clk);  // due again one period after its late run
  EXPECT_EQ(late.runs, 2);
}

TEST(Scheduler, WatchdogIsNeverSkipped) {
  FakeTime clk;
  Probe hog{&clk, 5000}, dog{&clk, 20}, other{&clk, 20};
  const TaskSpec table[] = {
      {"hog", work, &hog, 0.0f, 900, 0, false},
      {"watchdog", work, &dog, 0.0f, 50, 1, true},
      {"other", work, &other, 0.0f, 50, 2, false},
  };
  Scheduler s;
  ASSERT_TRUE(s.init(table, 3, 1000).ok());
  for (int i = 0; i < 5; ++i) s.tick(i * 1000, clk);  // hog overruns the whole tick each time
  EXPECT_EQ(dog.runs, 5);
  EXPECT_EQ(other.runs, 0);
  EXPECT_EQ(s.stats(2).skips, 5u);
  EXPECT_EQ(s.stats(1).skips, 0u);
  EXPECT_EQ(s.stats(0).overruns, 5u);
  EXPECT_EQ(s.tick_stats().overruns, 5u);
  EXPECT_EQ(s.tick_stats().max_us, 5020u);
}

TEST(Scheduler, CountsOverrunsAndMinMeanMax) {
  FakeTime clk;
  Probe p{&clk, 0};
  const TaskSpec table[] = {{"p", work, &p, 0.0f, 200, 0, false}};
  Scheduler s;
  ASSERT_TRUE(s.init(table, 1, 10000).ok());
  const int64_t costs[] = {100, 300, 200, 50, 201};
  int64_t t = 0;
  for (int64_t c : costs) {
    p.cost_us = c;
    s.tick(t, clk);
    t += 1000;
  }
  const TaskStats& st = s.stats(0);
  EXPECT_EQ(st.count, 5u);
  EXPECT_EQ(st.min_us, 50u);
  EXPECT_EQ(st.max_us, 300u);
  EXPECT_EQ(st.total_us, 851u);
  EXPECT_FLOAT_EQ(st.mean_us(), 170.2f);
  EXPECT_EQ(st.overruns, 2u);  // 300 and 201 exceed 200; 200 does not
  EXPECT_EQ(st.last_us, 201u);
  s.reset_stats();
  EXPECT_EQ(s.stats(0).count, 0u);
}

TEST(Scheduler, CountsSlipsWhenAPeriodIsMissed) {
  FakeTime clk;
  Probe p{&clk, 10};
  const TaskSpec table[] = {{"p", work, &p, 100.0f, 100, 0, false}};  // every 10 ms
  Scheduler s;
  ASSERT_TRUE(s.init(table, 1, 1000).ok());
  s.tick(0, clk);
  s.tick(10000, clk);
  s.tick(21000, clk);  // 1 ms late: not a slip
  EXPECT_EQ(s.stats(0).slips, 0u);
  EXPECT_EQ(s.next_due_us(), 30000);  // keeps its phase
  s.tick(55000, clk);  // due at 30000: 40000 and 50000 missed
  EXPECT_EQ(s.stats(0).slips, 1u);
  EXPECT_EQ(s.next_due_us(), 65000);  // phase restarts, no catch-up burst
  s.tick(60000, clk);
  EXPECT_EQ(p.runs, 4);
}

TEST(Scheduler, TasksSeeTheControlTimeButAreTimedByTheTimeSource) {
  FakeTime clk;
  clk.t = 123456789;  // a CPU clock unrelated to control time
  Probe p{&clk, 42};
  const TaskSpec table[] = {{"p", work, &p, 30.0f, 100, 0, false}};
  Scheduler s;
  ASSERT_TRUE(s.init(table, 1, 1000).ok());
  s.tick(5, clk);
  EXPECT_EQ(p.last_now, 5);
  EXPECT_EQ(s.stats(0).last_us, 42u);
  EXPECT_EQ(s.stats(0).last_run_us, 5);
  EXPECT_EQ(s.next_due_us(), 5 + 33333);
}

}  // namespace
