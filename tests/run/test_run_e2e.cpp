// SPDX-License-Identifier: MIT
// `lrnav run --config FILE` end to end: the real executable with the replay camera
// (`replay:` the drive_00c renders, paced at the configured rate) against the simulated
// Pioneer controller over loopback TCP. A tap between the two logs every command with its
// time, as the simulated controller receives it; a datagram socket plays systemd's
// notification socket. Checks: READY/WATCHDOG/STATUS/STOPPING, velocity commands, SIGTERM ->
// zero velocity and motors off before exit, the flight recorder read back by `lrnav log`,
// resident memory (issue 7: at most 8 MiB), an invalid configuration (exit 2, the base never
// gets ENABLE or VEL) and the base link going silent (zero velocity within 200 ms).
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "core/flight_record.h"
#include "drivers/os/flight_recorder.h"
#include "drivers/p3at/protocol.h"
#include "drivers/p3at_sim/sim_server.h"
#include "run_harness.h"
#include "tests/support/command.h"

namespace lrnav {
namespace {

using p3at::Cmd;
using p3at_sim::SimController;
using p3at_sim::SimServer;
using test::Child;
using test::CommandTap;
using test::mono_us;
using test::NotifySocket;
using test::TempDir;
using test::WireCommand;

const std::string kDrive = std::string(LRNAV_SHARED_DIR) + "/datasets/corridor-renders/drive_00c";

bool is(const WireCommand& c, Cmd cmd) { return c.cmd == static_cast<uint8_t>(cmd); }

bool nonzero_velocity_sent(const std::vector<WireCommand>& log) {
  for (const WireCommand& c : log)
    if ((is(c, Cmd::vel) || is(c, Cmd::rvel)) && c.value != 0) return true;
  return false;
}

class Run : public ::testing::Test {
 protected:
  void SetUp() override {
    if (access(kDrive.c_str(), R_OK) != 0) GTEST_SKIP() << "no replay frames at " << kDrive;
    ASSERT_TRUE(server_.serve_tcp("127.0.0.1", 0).ok());
    tap_ = std::make_unique<CommandTap>(server_.port());
    ASSERT_TRUE(tap_->ok());
    notify_ = std::make_unique<NotifySocket>(dir_ / "notify");
    ASSERT_TRUE(notify_->ok());
  }

  std::string write_config(const std::string& extra_base = "", const std::string& extra_top = "", int slots = 4096) {
    const std::string path = dir_ / "lrnav.toml";
    std::ofstream f(path);
    f << "log_level = \"info\"\n" << extra_top
      << "[log]\nflight_recorder = \"flight.bin\"\nflight_recorder_slots = " << slots << "\nstatus_interval_s = 1\n"
      << "[camera]\ndevice = \"replay:" << kDrive << "\"\nfps = 30\n"
      << "[base]\nport = \"tcp:127.0.0.1:" << tap_->port() << "\"\nmax_speed_mps = 0.4\n" << extra_base;
    return path;
  }

  std::unique_ptr<Child> start(const std::string& config) {
    std::vector<std::string> env = {"NOTIFY_SOCKET=" + notify_->path(), "WATCHDOG_USEC=1000000"};
    ::unsetenv("WATCHDOG_PID");
    return std::make_unique<Child>("run --config " + config, env, dir_ / "stderr.txt");
  }

  // Polls until pred() or the timeout; drains the notification socket meanwhile.
  template <class P>
  bool wait_for(P pred, int timeout_ms) {
    const int64_t end = mono_us() + int64_t{timeout_ms} * 1000;
    while (mono_us() < end) {
      notify_->drain();
      if (pred()) return true;
      ::usleep(1000);
    }
    notify_->drain();
    return pred();
  }

  std::string stderr_text() { return test::read_file(dir_ / "stderr.txt"); }

  TempDir dir_{"run"};
  SimServer server_;
  std::unique_ptr<CommandTap> tap_;
  std::unique_ptr<NotifySocket> notify_;
};

TEST_F(Run, ExploresNotifiesAndStopsTheMotorsOnSigterm) {
  // A full ring of the default size from an earlier run: lrnav continues it (reading every
  // slot at open), so the whole 1 MiB mapping is resident, as after nine minutes of running.
  const std::string cfg = write_config("", "", 16384);
  {
    os::FlightRecorder old;
    ASSERT_TRUE(old.open((dir_ / "flight.bin").c_str(), 16384, 0).ok());
    for (int i = 0; i < 16384; ++i) {
      FlightRecord r;
      r.kind = FlightKind::task_stats;
      r.t_us = i;
      std::memcpy(r.task.name, "earlier", 8);
      ASSERT_TRUE(old.append(r).ok());
    }
  }
  auto child = start(cfg);
  ASSERT_TRUE(wait_for([&] { return notify_->count_prefix("READY=1") > 0 || !child->running(); }, 15000))
      << stderr_text();
  ASSERT_TRUE(child->running()) << stderr_text();
  // READY follows the ENABLE 1 on the wire; the simulated controller's thread may not have
  // read it yet (seen under ThreadSanitizer).
  wait_for([&] { return server_.with([](SimController& c) { return c.motors_enabled(); }); }, 2000);
  EXPECT_TRUE(server_.with([](SimController& c) { return c.motors_enabled(); }));
  ASSERT_TRUE(wait_for([&] { return nonzero_velocity_sent(tap_->commands()); }, 15000))
      << "no velocity command reached the base\n" << stderr_text();
  // Let it run past a few STATUS lines (status_interval_s = 1) and keep-alives (every 0.5 s).
  wait_for([&] { return notify_->count_prefix("STATUS=") >= 4; }, 6000);
  EXPECT_GE(notify_->count_prefix("STATUS="), 3u);
  EXPECT_GE(notify_->count_prefix("WATCHDOG=1"), 4u);
  for (auto it = notify_->messages().rbegin(); it != notify_->messages().rend(); ++it) {
    if (it->text.rfind("STATUS=", 0) != 0) continue;
    std::printf("[ lrnav run ] last status: %s\n", it->text.c_str());
    EXPECT_NE(it->text.find(" fps, cpu "), std::string::npos) << it->text;
    break;
  }

  // Resident memory (issue 7: at most 8 MiB). Natively only: under an emulator the pid is
  // the emulator's.
  const long rss = test::proc_status_kb(child->pid(), "VmRSS");
  const long anon = test::proc_status_kb(child->pid(), "RssAnon");
  const long file = test::proc_status_kb(child->pid(), "RssFile");
  const long shmem = test::proc_status_kb(child->pid(), "RssShmem");
  const long hwm = test::proc_status_kb(child->pid(), "VmHWM");
  std::printf("[ lrnav run ] VmRSS %ld kB (anon %ld, file %ld, shmem %ld), VmHWM %ld kB\n", rss, anon, file, shmem,
              hwm);
  std::printf("[ lrnav run ] largest resident mappings:\n%s", test::largest_mappings(child->pid(), 8).c_str());
  // Natively and uninstrumented only: under an emulator the pid is the emulator's, and a
  // sanitizer's shadow memory and allocator (TSan: 24 MiB here) are not the program's.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  constexpr bool kSanitized = true;
#else
  constexpr bool kSanitized = false;
#endif
  if (std::string(LRNAV_EMULATOR).empty() && !kSanitized) {
    EXPECT_GT(rss, 0);
    EXPECT_LE(rss, 8 * 1024) << "issue 7: lrnav run at most 8 MiB resident";
  }

  const size_t before_stop = tap_->commands().size();
  child->signal(SIGTERM);
  EXPECT_EQ(child->wait(5000), 0) << stderr_text();
  wait_for([&] { return notify_->count_prefix("STOPPING=1") > 0; }, 500);
  EXPECT_EQ(notify_->count_prefix("STOPPING=1"), 1u);
  // Order on the notification socket: READY first, STOPPING last.
  ASSERT_FALSE(notify_->messages().empty());
  EXPECT_EQ(notify_->messages().front().text.rfind("STATUS=", 0), 0u);  // "starting" before READY
  EXPECT_EQ(notify_->messages().back().text, "STOPPING=1");

  // What the robot received after SIGTERM: the last VEL and RVEL are zero, and ENABLE 0
  // follows them, then CLOSE; the controller agrees.
  const std::vector<WireCommand> log = tap_->commands();
  ASSERT_GT(log.size(), before_stop);
  int last_vel = -1, last_rvel = -1, last_disable = -1, last_close = -1, last_enable1 = -1;
  for (int i = 0; i < static_cast<int>(log.size()); ++i) {
    const WireCommand& c = log[static_cast<size_t>(i)];
    if (is(c, Cmd::vel)) last_vel = i;
    if (is(c, Cmd::rvel)) last_rvel = i;
    if (is(c, Cmd::enable) && c.value == 0) last_disable = i;
    if (is(c, Cmd::enable) && c.value != 0) last_enable1 = i;
    if (c.cmd == static_cast<uint8_t>(p3at::kClose)) last_close = i;
  }
  ASSERT_GE(last_vel, 0);
  ASSERT_GE(last_rvel, 0);
  EXPECT_EQ(log[static_cast<size_t>(last_vel)].value, 0);
  EXPECT_EQ(log[static_cast<size_t>(last_rvel)].value, 0);
  EXPECT_GT(last_disable, last_vel);
  EXPECT_GT(last_disable, last_rvel);
  EXPECT_GT(last_disable, last_enable1);
  EXPECT_GT(last_close, last_disable);
  // The tap sees the bytes before the simulated controller's thread has read them: give it
  // a moment (on a loaded machine the last ENABLE 0 can still be in the pipe).
  wait_for([&] { return !server_.with([](SimController& c) { return c.motors_enabled(); }); }, 1000);
  EXPECT_FALSE(server_.with([](SimController& c) { return c.motors_enabled(); }));
  EXPECT_EQ(server_.with([](SimController& c) { return c.target_v_mps(); }), 0.0f);
  EXPECT_EQ(server_.with([](SimController& c) { return c.target_w_radps(); }), 0.0f);

  const std::string err = stderr_text();
  EXPECT_NE(err.find("<5>run: ready"), std::string::npos) << err;
  EXPECT_NE(err.find("<5>run: SIGTERM: stopping the motors"), std::string::npos) << err;

  // The flight recorder reads back with `lrnav log`: ticks, events, task statistics.
  const test::CommandResult readback = test::run_lrnav("log " + (dir_ / "flight.bin") + " 2>/dev/null");
  ASSERT_EQ(readback.status, 0);
  const std::string& csv = readback.out;
  size_t ticks = 0, tasks = 0, events = 0;
  bool started = false, stopped = false, transition = false, moved = false;
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("seq,t_s,kind,state,flags,", 0), 0u) << line;
  while (std::getline(in, line)) {
    if (line.find(",tick,") != std::string::npos) {
      ++ticks;
      // cmd_v_mps is the 10th column.
      std::vector<std::string> col;
      std::stringstream ls(line);
      for (std::string c; std::getline(ls, c, ',');) col.push_back(c);
      if (col.size() > 9 && std::strtod(col[9].c_str(), nullptr) > 0.0) moved = true;
    }
    if (line.find(",task,") != std::string::npos && line.find(",earlier,") == std::string::npos) ++tasks;
    if (line.find(",event,") != std::string::npos) {
      ++events;
      started = started || line.find(",1,0,started") != std::string::npos;
      stopped = stopped || line.find("SIGTERM: stopped") != std::string::npos;
      transition = transition || line.find(">") != std::string::npos;  // "from>to reason"
    }
  }
  std::printf("[ lrnav run ] flight recorder: %zu ticks, %zu task records, %zu events\n", ticks, tasks, events);
  EXPECT_GT(ticks, 60u);  // several seconds at 30 Hz
  EXPECT_GE(tasks, 6u);
  EXPECT_TRUE(started);
  EXPECT_TRUE(stopped);
  EXPECT_TRUE(transition) << "an explorer transition is recorded";
  EXPECT_TRUE(moved) << "a tick with a forward command";
}

TEST_F(Run, SigintStopsTheMotorsToo) {
  auto child = start(write_config());
  ASSERT_TRUE(wait_for([&] { return notify_->count_prefix("READY=1") > 0 || !child->running(); }, 15000))
      << stderr_text();
  ASSERT_TRUE(wait_for([&] { return nonzero_velocity_sent(tap_->commands()); }, 15000)) << stderr_text();
  child->signal(SIGINT);
  EXPECT_EQ(child->wait(5000), 0) << stderr_text();
  EXPECT_NE(stderr_text().find("<5>run: SIGINT: stopping the motors"), std::string::npos) << stderr_text();
  const std::vector<WireCommand> log = tap_->commands();
  int last_vel = -1, last_disable = -1;
  for (int i = 0; i < static_cast<int>(log.size()); ++i) {
    const WireCommand& c = log[static_cast<size_t>(i)];
    if (is(c, Cmd::vel) || is(c, Cmd::rvel)) {
      last_vel = i;
      EXPECT_TRUE(c.value == 0 || last_disable < 0 || i < last_disable);
    }
    if (is(c, Cmd::enable) && c.value == 0) last_disable = i;
  }
  ASSERT_GE(last_vel, 0);
  EXPECT_EQ(log[static_cast<size_t>(last_vel)].value, 0);
  EXPECT_GT(last_disable, last_vel);
  EXPECT_FALSE(server_.with([](SimController& c) { return c.motors_enabled(); }));
}

TEST_F(Run, InvalidConfigurationExitsTwoAndNothingMoves) {
  const std::string cfg = write_config("max_turn_dps = 900.0\n", "bogus_key = 1\n");
  auto child = start(cfg);
  EXPECT_EQ(child->wait(10000), 2);
  const std::string err = stderr_text();
  EXPECT_NE(err.find("lrnav.toml:2: bogus_key: unknown key"), std::string::npos) << err;
  EXPECT_NE(err.find("base.max_turn_dps: 900.0 is out of range"), std::string::npos) << err;
  EXPECT_NE(err.find("nothing moves with it"), std::string::npos) << err;
  ::usleep(100000);
  EXPECT_EQ(tap_->clients(), 0u) << "the base was never even connected";
  EXPECT_EQ(server_.with([](SimController& c) { return c.counters().enables; }), 0u);
  EXPECT_EQ(server_.with([](SimController& c) { return c.counters().vel_cmds; }), 0u);
  notify_->drain();
  EXPECT_EQ(notify_->count_prefix("READY=1"), 0u);
}

TEST_F(Run, BaseLinkLostCommandsZeroWithin200ms) {
  auto child = start(write_config());
  ASSERT_TRUE(wait_for([&] { return notify_->count_prefix("READY=1") > 0 || !child->running(); }, 15000))
      << stderr_text();
  std::vector<double> stops_ms;
  for (int trial = 0; trial < 3; ++trial) {
    // Wait until the robot is being driven (the last VEL or RVEL is non-zero).
    size_t from = 0;
    const bool moving = wait_for(
        [&] {
          const auto log = tap_->commands();
          int v = 0, w = 0;
          for (const WireCommand& c : log) {
            if (is(c, Cmd::vel)) v = c.value;
            if (is(c, Cmd::rvel)) w = c.value;
          }
          from = log.size();
          return v != 0 || w != 0;
        },
        15000);
    if (!moving && trial > 0) break;  // after a fault the explorer may stay in recovery
    ASSERT_TRUE(moving) << stderr_text();
    const int64_t t0 = mono_us();
    server_.with([](SimController& c) { c.faults().silent = true; });
    int64_t t_zero = -1;
    wait_for(
        [&] {
          const auto log = tap_->commands();
          bool vel0 = false, rvel0 = false;
          for (size_t i = from; i < log.size(); ++i) {
            const WireCommand& c = log[i];
            if (c.t_us < t0) continue;
            if (is(c, Cmd::vel)) vel0 = c.value == 0;
            if (is(c, Cmd::rvel)) rvel0 = c.value == 0;
            if (vel0 && rvel0) {
              t_zero = c.t_us;
              return true;
            }
          }
          return false;
        },
        2000);
    server_.with([](SimController& c) { c.faults().silent = false; });
    ASSERT_GT(t_zero, 0) << "no zero velocity after the link went silent\n" << stderr_text();
    const double ms = static_cast<double>(t_zero - t0) * 1e-3;
    stops_ms.push_back(ms);
    std::printf("[ lrnav run ] trial %d: base link silent -> VEL 0 + RVEL 0 at the controller after %.1f ms\n", trial,
                ms);
    // Natively the 200 ms of issue 6; under an emulator (a cross build's tests) the loop runs
    // many times slower, so only a bound that shows the path works.
    EXPECT_LE(ms, std::string(LRNAV_EMULATOR).empty() ? 200.0 : 2000.0)
        << "issue 6: a lost base link commands zero velocity within 200 ms";
  }
  child->signal(SIGTERM);
  EXPECT_EQ(child->wait(5000), 0) << stderr_text();
  const std::string err = stderr_text();
  EXPECT_NE(err.find("base_lost raised: commanding zero velocity"), std::string::npos) << err;
  ASSERT_FALSE(stops_ms.empty());
}

}  // namespace
}  // namespace lrnav
