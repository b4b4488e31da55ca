// SPDX-License-Identifier: MIT
// One closed-loop simulation: the whole controller (firmware/controller.h: scheduler,
// perception, explorer, watchdog) on the simulated camera and base of drivers/sim, in
// simulated time on a ManualClock, scored from the true pose. Used by `lrnav sim` and by the
// closed-loop tests.
//
// The controller sees only hal::Camera (rendered frames) and hal::Base (odometry, status);
// the true pose goes to the log and the score, never back into the loop.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "drivers/sim/obstacles.h"
#include "drivers/sim/render.h"
#include "drivers/sim/score.h"
#include "drivers/sim/sim_base.h"
#include "drivers/sim/sim_camera.h"
#include "drivers/sim/world.h"
#include "firmware/controller.h"
#include "firmware/perception_stage.h"
#include "hal/clock.h"
#include "hal/log.h"

namespace lrnav::fw {

struct SimSessionOptions {
  uint64_t seed = 1;                 // sensor noise, odometry drift
  double fps = 30.0;                 // camera frame rate
  sim::CameraModel camera{};
  sim::BaseParams base{};            // seed is overwritten by `seed`
  sim::RenderOptions render{};       // seed is overwritten by `seed`
  ControllerConfig controller{};
};

// What a run achieved so far (all from the simulator's side).
struct SimSummary {
  double sim_s = 0.0;
  double distance_m = 0.0;
  uint32_t collisions = 0;            // with walls
  double min_clearance_m = 0.0;
  uint32_t obstacle_collisions = 0;   // with boxes or people
  double min_obstacle_clearance_m = -1.0;  // -1: the world has none
  uint32_t protective_stops = 0;      // the safety layer's
  uint32_t safety_interventions = 0;  // slow, stop, hold
  uint32_t blocked = 0;               // stops that lasted blocked_after_us
  uint32_t wall_guards = 0;           // the explorer's own stops before the layer's (sonar wall guard)
  double coverage = 0.0;             // fraction of the floor within 1 m of the path
  int corridors_visited = 0;
  int corridors = 0;
  uint32_t ends = 0, turns = 0, dead_ends = 0, recoveries = 0, scans = 0, transitions = 0;
  uint32_t frames = 0;
};

class SimSession {
 public:
  // cpu: the host clock the scheduler measures task work with (simulated time is not CPU
  // time); log: the controller's log. Both must outlive the session.
  SimSession(const sim::World& world, const SimSessionOptions& opt, const hal::Clock& cpu, hal::Log& log);
  SimSession(const SimSession&) = delete;
  SimSession& operator=(const SimSession&) = delete;
  ~SimSession();

  // Takes the perception stage, initialises and starts the controller.
  Status start(std::unique_ptr<PerceptionStage> perception);
  // One control tick, then the clock moves to the next due time; scores the true pose.
  void step();
  void stop();
  // Fault injection: the simulated sonar ring stops reporting (readings keep their age).
  void set_sonar_silent(bool silent) { base_.sonar_ring().set_silent(silent); }

  [[nodiscard]] double sim_seconds() const;   // since start()
  [[nodiscard]] int64_t start_us() const { return t0_us_; }  // control time of start()
  [[nodiscard]] SimSummary summary() const;
  [[nodiscard]] const sim::SimBase& base() const { return base_; }
  [[nodiscard]] const sim::Scorer& scorer() const { return scorer_; }
  [[nodiscard]] const sim::SimCamera& camera() const { return camera_; }
  [[nodiscard]] const Controller& controller() const { return *controller_; }
  [[nodiscard]] const sim::World& world() const { return world_; }
  [[nodiscard]] const sim::Obstacles& obstacles() const { return obstacles_; }  // scoring only
  [[nodiscard]] const sim::WallMap& map() const { return map_; }                // scoring only

 private:
  sim::World world_;
  SimSessionOptions opt_;
  const hal::Clock& cpu_;
  hal::Log& log_;
  sim::WallMap map_;
  sim::Renderer renderer_;
  sim::Obstacles obstacles_;
  hal::ManualClock clock_;
  sim::SimBase base_;
  sim::SimCamera camera_;
  sim::Scorer scorer_;
  std::unique_ptr<PerceptionStage> perception_;
  std::unique_ptr<Controller> controller_;
  int64_t t0_us_ = 0;
  bool running_ = false;
};

}  // namespace lrnav::fw
