// SPDX-License-Identifier: MIT
// The explorer in closed loop with the simulator and ground-truth perception (TruthPerception:
// the simulator's heading and distance with noise, entropy from the rendered frames), so these
// runs test the explorer and the controller apart from the perception pipeline. The closed-loop
// tests with the production perception are in tests/sim. Asserted: no collision, minimum
// clearance >= 0.15 m, and the coverage measured for these worlds (docs/algorithms/explorer.md).
#include <gtest/gtest.h>

#include <string>

#include "drivers/sim/world_toml.h"
#include "tests/explore/sim_loop.h"

namespace {

struct Case {
  const char* world;  // under worlds/, "" = the built-in floor plan
  double minutes;
  uint64_t seed;
  double min_coverage;
};

class TruthLoop : public ::testing::TestWithParam<Case> {};

TEST_P(TruthLoop, NoCollisionClearanceAndCoverage) {
  const Case& c = GetParam();
  lrnav::sim::World w = lrnav::sim::default_world();
  std::string err;
  if (c.world[0] != '\0') {
    ASSERT_TRUE(lrnav::sim::load_world_file(std::string(LRNAV_SOURCE_DIR) + "/worlds/" + c.world, w, err).ok()) << err;
  }
  lrnav::test::LoopOptions o;
  o.minutes = c.minutes;
  o.seed = c.seed;
  // Ground-truth perception has no heading pull near openings (so the opening cue that lets
  // the production configuration probe the sides only every 3 m never fires) and no heading
  // bias: it runs the explorer's dense-probe configuration, tuned for an unbiased heading,
  // without the pull rejection (an answer to the production measures' pull towards openings,
  // on by default since 2026-12-14; with it on here the built-in world's seed 3 ends at 73 %,
  // the trajectory reshuffled by the rule acting on noise alone).
  lrnav::explore::ExplorerConfig& e = o.controller.explorer;
  e.pull_reject_deg = 0.0f;
  e.lateral_on_steered = false;
  e.side_probe_interval_m = 1.0f;
  e.heading_snap_gain = 0.05f;
  e.probe_align_max_deg = 0.0f;
  e.straight_keeps_frame = false;
  // Its side test keeps the 0.4 bits it was tuned with: the production default went to 0.15
  // for the pulled measures in 3 m corridors (2026-12-14); with 0.15 here the built-in world's
  // seed 3 and small_t's seed 1 ended below their coverage.
  e.side_open_drop_bits = 0.4f;
  const lrnav::test::LoopResult r = lrnav::test::run_loop(w, o);
  ASSERT_TRUE(r.error.empty()) << r.error;
  RecordProperty("coverage", std::to_string(r.coverage));
  RecordProperty("min_clearance_m", std::to_string(r.min_clearance_m));
  EXPECT_EQ(r.collisions, 0u) << r.events;
  EXPECT_GE(r.min_clearance_m, 0.15) << r.events;
  EXPECT_GE(r.coverage, c.min_coverage);
  EXPECT_GT(r.ends, 5u);
}

INSTANTIATE_TEST_SUITE_P(Worlds, TruthLoop,
                         ::testing::Values(Case{"", 30.0, 2, 0.80}, Case{"", 30.0, 3, 0.80},
                                           Case{"small_t.toml", 30.0, 1, 0.85}, Case{"small_t.toml", 30.0, 3, 0.85},
                                           Case{"facing_wall.toml", 30.0, 1, 0.85},
                                           Case{"facing_wall.toml", 30.0, 2, 0.85}));

}  // namespace
