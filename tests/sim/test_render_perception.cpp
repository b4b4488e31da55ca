// SPDX-License-Identifier: MIT
// The simulator's frames are close enough to the shared renders for the production
// perception (core/perception.h) to work on them: an orientation sweep like the render set's
// (yaw -20..20 deg in 1 deg steps at three stations 4.57 m apart, section 8.1), scored like
// docs/simulation.md's table.
#include <gtest/gtest.h>

#include <cmath>

#include "core/calibration.h"
#include "core/perception.h"
#include "drivers/sim/render.h"

namespace lrnav::sim {
namespace {

struct SweepResult {
  double rms_deg = 0.0;
  int bad = 0;   // frames with the fused heading more than 5 deg off
  int n = 0;
};

SweepResult sweep(double width_m) {
  World w;
  w.corridors = {Rect{-0.5 * width_m, 0, 0.5 * width_m, 26}};
  WallMap m;
  m.build(w.corridors);
  Renderer r;
  r.init(w, m, CameraModel{}, RenderOptions{});
  static Perception<32, 24> p;
  EXPECT_TRUE(p.init(PerceptionConfig{}, default_calibration()).ok());
  SweepResult res;
  double se = 0;
  for (double z : {2.0, 6.57, 11.14}) {
    for (int yaw = -20; yaw <= 20; ++yaw) {
      NavFrame f;
      r.reset(static_cast<uint64_t>(yaw + 100));
      r.render(0, z, yaw, f);
      p.reset();
      const PerceptionOutput& o = p.process(f, 0, 0.0f);
      EXPECT_TRUE(o.heading_raw_valid) << "z " << z << " yaw " << yaw;
      const double e = static_cast<double>(o.heading_raw_deg) - yaw;
      se += e * e;
      res.bad += std::fabs(e) > 5.0;
      ++res.n;
    }
  }
  res.rms_deg = std::sqrt(se / res.n);
  return res;
}

TEST(RenderPerception, HeadingFromSimulatedFramesIsAccurate) {
  for (double width : {1.8, 2.0, 3.0}) {
    const SweepResult s = sweep(width);
    EXPECT_LT(s.rms_deg, 2.0) << "corridor " << width << " m wide";
    EXPECT_LE(s.bad, 3) << "corridor " << width << " m wide: " << s.bad << " of " << s.n << " frames > 5 deg off";
  }
}

}  // namespace
}  // namespace lrnav::sim
