// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <string>

#include "drivers/p3at/port_spec.h"

namespace lrnav::p3at {
namespace {

TEST(PortSpec, ParsesTheThreeKinds) {
  PortSpec s;
  char err[200];
  ASSERT_TRUE(parse_port_spec("serial:/dev/ttyS0", s, err, sizeof err));
  EXPECT_EQ(s.kind, PortKind::serial);
  EXPECT_STREQ(s.path.data(), "/dev/ttyS0");
  EXPECT_EQ(s.baud, 9600);
  ASSERT_TRUE(parse_port_spec("serial:/dev/ttyUSB1@115200", s, err, sizeof err));
  EXPECT_STREQ(s.path.data(), "/dev/ttyUSB1");
  EXPECT_EQ(s.baud, 115200);
  ASSERT_TRUE(parse_port_spec("tcp:localhost:8101", s, err, sizeof err));
  EXPECT_EQ(s.kind, PortKind::tcp);
  EXPECT_STREQ(s.path.data(), "localhost");
  EXPECT_EQ(s.port, 8101);
  ASSERT_TRUE(parse_port_spec("can:vcan0", s, err, sizeof err));
  EXPECT_EQ(s.kind, PortKind::can);
  EXPECT_STREQ(s.path.data(), "vcan0");
}

TEST(PortSpec, ErrorsNameTheProblem) {
  PortSpec s;
  char err[200];
  EXPECT_FALSE(parse_port_spec("serial:/dev/ttyS0@1234", s, err, sizeof err));
  EXPECT_NE(std::string(err).find("baud '1234'"), std::string::npos) << err;
  EXPECT_FALSE(parse_port_spec("tcp:host", s, err, sizeof err));
  EXPECT_NE(std::string(err).find("tcp:HOST:PORT"), std::string::npos) << err;
  EXPECT_FALSE(parse_port_spec("tcp:host:99999", s, err, sizeof err));
  EXPECT_NE(std::string(err).find("'99999'"), std::string::npos) << err;
  EXPECT_FALSE(parse_port_spec("usb:/dev/x", s, err, sizeof err));
  EXPECT_NE(std::string(err).find("unknown kind"), std::string::npos) << err;
  EXPECT_FALSE(parse_port_spec("", s, err, sizeof err));
  EXPECT_FALSE(parse_port_spec("serial:", s, err, sizeof err));
  EXPECT_FALSE(parse_port_spec("can:averyveryverylongname", s, err, sizeof err));
  EXPECT_EQ(hostbaud_code(38400), 2);
  EXPECT_EQ(hostbaud_code(300), -1);
}

}  // namespace
}  // namespace lrnav::p3at
