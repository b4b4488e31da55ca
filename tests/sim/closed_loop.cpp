// SPDX-License-Identifier: MIT
// Closed loop per world (issue #4 "must show"): the whole controller with the production
// perception on the simulated camera and base, a few simulated minutes per world (CI keeps the
// whole suite under 30 minutes on 2 cores; the 30-minute runs are in docs/simulation.md).
// Asserted: no collision, minimum clearance >= 0.15 m, and the coverage that the run's length
// allows (kMinCoverage per world, measured with docs/simulation.md's 30-minute runs in mind).
#include <gtest/gtest.h>

#include <string>

#include "drivers/sim/world_toml.h"
#include "firmware/sim_session.h"

namespace lrnav::fw {
namespace {

struct Case {
  const char* world;      // file under worlds/, or "" for the built-in floor plan
  double minutes;
  double min_coverage;    // after `minutes`
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << (c.world[0] ? c.world : "built-in") << " " << c.minutes << " min";
}

class ClosedLoop : public ::testing::TestWithParam<Case> {};

TEST_P(ClosedLoop, NoCollisionClearanceAndCoverage) {
  const Case& c = GetParam();
  sim::World world = sim::default_world();
  if (c.world[0] != '\0') {
    std::string err;
    ASSERT_TRUE(sim::load_world_file(std::string(LRNAV_SOURCE_DIR) + "/worlds/" + c.world, world, err).ok()) << err;
  }
  std::unique_ptr<PerceptionStage> perception;
  ASSERT_TRUE(make_core_perception(perception).ok()) << "the production perception must be in the build";
  // The scheduler's work clock stands still: no task is ever skipped for lack of time, so the
  // run is the same on a loaded CI machine as on an idle one (lrnav sim measures real CPU).
  hal::ManualClock cpu;
  hal::NullLog log;
  SimSessionOptions opt;
  opt.seed = 1;
  SimSession s(world, opt, cpu, log);
  ASSERT_TRUE(s.start(std::move(perception)).ok());
  while (s.sim_seconds() < c.minutes * 60.0) s.step();
  s.stop();
  const SimSummary m = s.summary();
  RecordProperty("coverage", std::to_string(m.coverage));
  RecordProperty("min_clearance_m", std::to_string(m.min_clearance_m));
  RecordProperty("distance_m", std::to_string(m.distance_m));
  EXPECT_EQ(m.collisions, 0u);
  EXPECT_GE(m.min_clearance_m, 0.15);
  EXPECT_GE(m.coverage, c.min_coverage) << "distance " << m.distance_m << " m, corridors " << m.corridors_visited
                                        << "/" << m.corridors << ", turns " << m.turns;
}

INSTANTIATE_TEST_SUITE_P(Worlds, ClosedLoop,
                         ::testing::Values(Case{"", 5.0, 0.30}, Case{"narrow_loop.toml", 5.0, 0.40},
                                           Case{"wide_plus.toml", 4.0, 0.40}, Case{"facing_wall.toml", 4.0, 0.40},
                                           Case{"comb.toml", 5.0, 0.35}, Case{"grid.toml", 5.0, 0.20},
                                           Case{"small_t.toml", 3.0, 0.60}),
                         [](const ::testing::TestParamInfo<Case>& i) {
                           std::string n = i.param.world[0] ? i.param.world : "builtin";
                           return n.substr(0, n.find('.'));
                         });

}  // namespace
}  // namespace lrnav::fw
