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
  uint32_t collisions = 0;
  double min_clearance_m = 0.0;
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

  [[nodiscard]] double sim_seconds() const;   // since start()
  [[nodiscard]] int64_t start_us() const { return t0_us_; }  // control time of start()
  [[nodiscard]] SimSummary summary() const;
  [[nodiscard]] const sim::SimBase& base() const { return base_; }
  [[nodiscard]] const sim::Scorer& scorer() const { return scorer_; }
  [[nodiscard]] const sim::SimCamera& camera() const { return camera_; }
  [[nodiscard]] const Controller& controller() const { return *controller_; }
  [[nodiscard]] const sim::World& world() const { return world_; }

 private:
  sim::World world_;
  SimSessionOptions opt_;
  const hal::Clock& cpu_;
  hal::Log& log_;
  sim::WallMap map_;
  sim::Renderer renderer_;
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
