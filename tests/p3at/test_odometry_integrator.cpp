// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <cmath>

#include "drivers/p3at/odometry_integrator.h"

namespace lrnav::p3at {
namespace {

TEST(Wrap15, ShortestSignedDifference) {
  EXPECT_EQ(wrap15_delta(0, 10), 10);
  EXPECT_EQ(wrap15_delta(10, 0), -10);
  EXPECT_EQ(wrap15_delta(32760, 5), 13);
  EXPECT_EQ(wrap15_delta(5, 32760), -13);
  EXPECT_EQ(signed15(32767), -1);
  EXPECT_EQ(signed15(100), 100);
}

TEST(OdometryIntegrator, IntegratesAcrossManyWraps) {
  // 100 m forward in 50 mm steps: the 15-bit counter wraps three times.
  OdometryIntegrator o(1.0);
  uint32_t raw = 0;
  ASSERT_TRUE(o.update(0, 0, 0));
  for (int i = 0; i < 2000; ++i) {
    raw = (raw + 50) & 0x7FFF;
    ASSERT_TRUE(o.update(static_cast<uint16_t>(raw), 0, 0));
  }
  EXPECT_NEAR(o.x_m(), 100.0, 1e-9);
  // and back, past zero to negative
  for (int i = 0; i < 2100; ++i) {
    raw = (raw + 0x8000 - 50) & 0x7FFF;
    ASSERT_TRUE(o.update(static_cast<uint16_t>(raw), 0, 0));
  }
  EXPECT_NEAR(o.x_m(), -5.0, 1e-9);
}

TEST(OdometryIntegrator, OldFirmwareUnitsAndSeeding) {
  OdometryIntegrator o(0.465);
  ASSERT_TRUE(o.update(32767, 1000, 1024));  // x seeded at -1 unit
  EXPECT_NEAR(o.x_m(), -0.465e-3, 1e-12);
  EXPECT_NEAR(o.y_m(), 0.465, 1e-12);
  EXPECT_NEAR(o.theta_rad(), M_PI / 2, 1e-12);
  ASSERT_TRUE(o.update(1, 1000, -2048));
  EXPECT_NEAR(o.x_m(), 0.465e-3, 1e-12);
  EXPECT_NEAR(std::abs(o.theta_rad()), M_PI, 1e-12);
}

TEST(OdometryIntegrator, RejectsImplausibleStep) {
  OdometryIntegrator o(1.0);
  ASSERT_TRUE(o.update(0, 0, 0));
  EXPECT_FALSE(o.update(5000, 0, 0));  // 5 m in one SIP
  EXPECT_NEAR(o.x_m(), 0.0, 1e-12);
  EXPECT_TRUE(o.update(40, 0, 0));
  EXPECT_NEAR(o.x_m(), 0.040, 1e-12);
}

}  // namespace
}  // namespace lrnav::p3at
