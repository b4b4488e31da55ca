// SPDX-License-Identifier: MIT
// The controller in closed loop with the simulator (drivers/sim), for the explorer's
// closed-loop tests and tuning. Perception is either the simulator's ground truth with noise
// (TruthPerception: isolates the explorer from the perception pipeline) or the production
// stage when this build has one.
#pragma once

#include <cstdint>
#include <string>

#include "drivers/sim/sim_base.h"
#include "drivers/sim/wall_map.h"
#include "drivers/sim/world.h"
#include "firmware/controller.h"
#include "core/perception.h"
#include "firmware/perception_stage.h"

namespace lrnav::test {

// Ground-truth perception: heading against the nearest corridor axis, distance along that
// axis to the wall ahead (from the camera), frame entropy from the frame itself.
class TruthPerception final : public fw::PerceptionStage {
 public:
  TruthPerception(const sim::SimBase& base, const sim::WallMap& map, uint64_t seed);
  fw::PerceptionSample process(const NavFrame& frame, int64_t t_us, float speed_mps) override;
  const char* name() const override { return "truth"; }
  double heading_sigma_deg = 1.0;
  double distance_sigma = 0.05;   // relative
  double max_heading_deg = 28.0;  // beyond this the vanishing point leaves the frame
  bool lateral = false;           // also report lateral offset and width

 private:
  double gauss();
  const sim::SimBase& base_;
  const sim::WallMap& map_;
  uint64_t rng_;
};

// The true lateral offset (> 0 right of the centre line) and width across the nearest corridor
// axis at the pose (for the truth perception and the trace; never a controller input).
bool truth_lateral(const sim::WallMap& map, const sim::Pose& p, float& lateral_m, float& width_m);

struct LoopOptions {
  double minutes = 5.0;
  uint64_t seed = 1;
  bool truth_perception = true;
  bool lateral = false;
  fw::ControllerConfig controller{};
  PerceptionConfig perception{};   // the production stage's configuration (-real)
  bool verbose = false;            // transitions to stderr
  const char* trace_csv = nullptr; // per-tick trace file
};

struct LoopResult {
  double sim_s = 0.0;
  double coverage = 0.0;
  double min_clearance_m = 0.0;
  double distance_m = 0.0;
  uint32_t collisions = 0;
  int corridors_visited = 0;
  int corridors = 0;
  uint32_t ends = 0, turns = 0, dead_ends = 0, recoveries = 0, scans = 0, gated_ticks = 0;
  uint32_t transitions = 0;
  uint32_t protective_stops = 0;   // the safety layer's
  uint32_t blocked = 0;            // the explorer's reactions to a blocked path
  std::string error;               // set when the loop could not start
  std::string events;              // collisions and near misses: time, pose, state
};

LoopResult run_loop(const sim::World& world, const LoopOptions& opt);

}  // namespace lrnav::test
