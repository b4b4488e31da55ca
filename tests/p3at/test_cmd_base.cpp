// SPDX-License-Identifier: MIT
// `lrnav base` end to end: the lrnav executable connects to the simulated controller over
// loopback TCP (and a pty), moves by odometry, stops, disables the motors, disconnects and
// prints the JSON object of issue 6.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <thread>

#include "drivers/p3at_sim/sim_server.h"
#include "tests/support/command.h"
#include "tests/support/json_probe.h"

namespace lrnav {
namespace {

using p3at_sim::SimController;
using p3at_sim::SimServer;

using Outcome = test::CommandResult;

Outcome run_lrnav(const std::string& args) { return test::run_lrnav(args + " 2>/dev/null"); }

using test::json_has_key;
using test::json_number;

class CmdBase : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(server_.serve_tcp("127.0.0.1", 0).ok());
    port_ = "tcp:127.0.0.1:" + std::to_string(server_.port());
  }
  SimServer server_;
  std::string port_;
};

TEST_F(CmdBase, ForwardHalfAMetreJson) {
  server_.with([](SimController& c) { c.set_battery_v(12.7f); });
  const Outcome r = run_lrnav("base --port " + port_ + " --forward 0.5 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  for (const char* k : {"start", "end", "x_m", "y_m", "theta_deg", "battery_v", "motors_enabled", "robot", "name",
                        "class", "subclass"})
    EXPECT_TRUE(json_has_key(r.out, k)) << k << " missing in " << r.out;
  EXPECT_NEAR(json_number(r.out, "start", "x_m"), 0.0, 1e-3);
  EXPECT_NEAR(json_number(r.out, "end", "x_m"), 0.5, 0.02) << r.out;
  EXPECT_NEAR(json_number(r.out, "end", "y_m"), 0.0, 0.005);
  EXPECT_NEAR(json_number(r.out, "", "battery_v"), 12.7, 0.05);
  EXPECT_NE(r.out.find("\"motors_enabled\": true"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"name\": \"lrnav-sim\""), std::string::npos);
  EXPECT_NE(r.out.find("\"class\": \"Pioneer\""), std::string::npos);
  EXPECT_NE(r.out.find("\"subclass\": \"p3at\""), std::string::npos);
  // The robot really moved that far and was left stopped, disabled and disconnected.
  EXPECT_NEAR(server_.with([](SimController& c) { return c.x_m(); }), 0.5, 0.02);
  EXPECT_FALSE(server_.with([](SimController& c) { return c.motors_enabled(); }));
  EXPECT_EQ(server_.with([](SimController& c) { return c.counters().closes; }), 1u);
}

TEST_F(CmdBase, TurnPositiveIsToTheRight) {
  const Outcome r = run_lrnav("base --port " + port_ + " --turn 90 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NEAR(json_number(r.out, "end", "theta_deg"), -90.0, 2.0) << r.out;  // CCW as the controller reports
  EXPECT_NEAR(server_.with([](SimController& c) { return c.theta_rad(); }), -M_PI / 2, 0.04);
}

TEST_F(CmdBase, BackwardsAndTextOutput) {
  const Outcome r = run_lrnav("base --port " + port_ + " --forward -0.3");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("robot:   lrnav-sim (Pioneer p3at)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("battery: 12.8 V"), std::string::npos) << r.out;
  EXPECT_NEAR(server_.with([](SimController& c) { return c.x_m(); }), -0.3, 0.02);
}

TEST_F(CmdBase, MotorsNeverEnabledFailsWithoutMoving) {
  // A controller that never confirms the motors (its e-stop is pressed).
  server_.with([](SimController& c) { c.faults().estop = true; });
  const Outcome r = run_lrnav("base --port " + port_ + " --forward 0.5 --json");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("\"motors_enabled\": false"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("did not enable the motors"), std::string::npos) << r.out;
  EXPECT_EQ(server_.with([](SimController& c) { return c.x_m(); }), 0.0);
}

TEST_F(CmdBase, LinkDyingMidMoveIsExitOne) {
  std::thread killer([&] {
    usleep(1500000);
    server_.with([](SimController& c) { c.faults().silent = true; });
  });
  const Outcome r = run_lrnav("base --port " + port_ + " --forward 5 --json");
  killer.join();
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("\"ok\": false"), std::string::npos) << r.out;
}

TEST_F(CmdBase, ShortSilenceMidMoveIsRiddenOut) {
  // 400 ms without status packets: the driver holds the base at zero velocity (stale link),
  // then the move carries on when packets flow again and still ends at the target.
  std::thread hiccup([&] {
    usleep(1500000);
    server_.with([](SimController& c) { c.faults().silent = true; });
    usleep(400000);
    server_.with([](SimController& c) { c.faults().silent = false; });
  });
  const Outcome r = run_lrnav("base --port " + port_ + " --forward 0.8 --json");
  hiccup.join();
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_GE(json_number(r.out, "", "link_interruptions"), 1.0) << r.out;
  EXPECT_NEAR(server_.with([](SimController& c) { return c.x_m(); }), 0.8, 0.03);
}

TEST_F(CmdBase, OverAPseudoTerminal) {
  SimServer pty;
  if (!pty.serve_pty().ok()) GTEST_SKIP() << "no pseudo-terminals";
  const Outcome r = run_lrnav(std::string("base --port serial:") + pty.slave_path() + " --forward 0.2 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NEAR(json_number(r.out, "end", "x_m"), 0.2, 0.02) << r.out;
}

TEST(CmdBaseArgs, BadInputIsExitTwoAndNoConnectionIsExitOne) {
  EXPECT_EQ(run_lrnav("base --port tcp:127.0.0.1:1 --forward 1 --turn 2").status, 2);
  EXPECT_EQ(run_lrnav("base --port tcp:127.0.0.1:1").status, 2);
  EXPECT_EQ(run_lrnav("base --port usb:x --forward 1").status, 2);
  EXPECT_EQ(run_lrnav("base --forward 1").status, 2);
  EXPECT_EQ(run_lrnav("base --port tcp:127.0.0.1:1 --forward abc").status, 2);
  EXPECT_EQ(run_lrnav("base --port tcp:127.0.0.1:1 --forward 0.1").status, 1);  // nothing listens on port 1
}

}  // namespace
}  // namespace lrnav
