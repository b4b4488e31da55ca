// SPDX-License-Identifier: MIT
// make_base(): the port spec picks the driver; a bad spec is an error with a message.
#include <gtest/gtest.h>

#include "drivers/p3at_sim/sim_server.h"
#include "firmware/base_factory.h"

namespace lrnav::fw {
namespace {

TEST(BaseFactory, TcpSpecBuildsAWorkingPioneerBase) {
  p3at_sim::SimServer sim;
  ASSERT_TRUE(sim.serve_tcp("127.0.0.1", 0).ok());
  BaseConfig cfg;
  cfg.port = "tcp:127.0.0.1:" + std::to_string(sim.port());
  cfg.max_speed_mps = 0.25;
  hal::NullLog log;
  auto b = make_base(cfg, log);
  ASSERT_TRUE(b.ok());
  ASSERT_TRUE((*b)->open().ok());
  EXPECT_STREQ((*b)->info().robot_class.data(), "Pioneer");
  EXPECT_EQ((*b)->sonar_count(), 16);
  (*b)->close();
}

TEST(BaseFactory, CanSpecBuildsTheCanBaseAndBadSpecsAreNamed) {
  BaseConfig cfg;
  hal::NullLog log;
  cfg.port = "can:lrnavnone0";
  auto c = make_base(cfg, log);
  ASSERT_TRUE(c.ok());
  EXPECT_EQ((*c)->sonar_count(), 0);  // the CAN base has no sonars
  EXPECT_FALSE((*c)->open().ok());    // no such interface here
  cfg.port = "bluetooth:x";
  std::string err;
  auto bad = make_base(cfg, log, &err);
  EXPECT_EQ(bad.status().code, Errc::invalid_argument);
  EXPECT_NE(err.find("unknown kind"), std::string::npos) << err;
}

}  // namespace
}  // namespace lrnav::fw
