// SPDX-License-Identifier: MIT
#include "firmware/sim_session.h"

namespace lrnav::fw {
namespace {

sim::BaseParams seeded(sim::BaseParams p, uint64_t seed) {
  p.seed = seed;
  return p;
}

}  // namespace

SimSession::SimSession(const sim::World& world, const SimSessionOptions& opt, const hal::Clock& cpu, hal::Log& log)
    : world_(world), opt_(opt), cpu_(cpu), log_(log),
      base_(map_, world_.start, seeded(opt.base, opt.seed)),
      camera_(renderer_, base_, clock_, opt.fps) {
  map_.build(world_.corridors);
  obstacles_.init(world_);
  base_.set_obstacles(&obstacles_);
  sim::RenderOptions ro = opt_.render;
  ro.seed = opt_.seed;
  renderer_.init(world_, map_, opt_.camera, ro);
  renderer_.set_obstacles(&obstacles_);
  scorer_.init(map_);
  clock_.set_us(1'000'000);  // control time starts at 1 s (0 reads as "never" in stats)
}

SimSession::~SimSession() { stop(); }

Status SimSession::start(std::unique_ptr<PerceptionStage> perception) {
  if (!perception) return Errc::invalid_argument;
  perception_ = std::move(perception);
  controller_ = std::make_unique<Controller>(camera_, base_, clock_, log_, *perception_, &cpu_);
  if (Status s = controller_->init(opt_.controller); !s) return s;
  t0_us_ = clock_.now_us();
  if (Status s = controller_->start(); !s) return s;
  running_ = true;
  scorer_.observe(base_.footprint());
  return {};
}

void SimSession::step() {
  if (!running_) return;
  controller_->tick();
  base_.advance_to(clock_.now_us());
  scorer_.observe(base_.footprint());
  const int64_t next = controller_->next_tick_us();
  clock_.sleep_until_us(next > clock_.now_us() ? next : clock_.now_us() + 1000);
}

void SimSession::stop() {
  if (!running_) return;
  controller_->stop();
  running_ = false;
}

double SimSession::sim_seconds() const { return static_cast<double>(clock_.now_us() - t0_us_) * 1e-6; }

SimSummary SimSession::summary() const {
  SimSummary s;
  s.sim_s = sim_seconds();
  s.distance_m = scorer_.distance_m();
  s.collisions = base_.collisions();
  s.min_clearance_m = scorer_.min_clearance_m();
  s.obstacle_collisions = base_.obstacle_collisions();
  s.min_obstacle_clearance_m = obstacles_.empty() ? -1.0 : base_.min_obstacle_clearance_m();
  s.coverage = scorer_.coverage();
  s.corridors_visited = scorer_.corridors_visited();
  s.corridors = static_cast<int>(world_.corridors.size());
  if (controller_) {
    const explore::ExplorerStats& e = controller_->explorer().stats();
    s.ends = e.ends;
    s.turns = e.turns;
    s.dead_ends = e.dead_ends;
    s.recoveries = e.recoveries;
    s.scans = e.scans;
    s.wall_guards = e.wall_guards;
    s.transitions = e.transitions;
    s.frames = controller_->telemetry().frames;
    s.protective_stops = controller_->safety().protective_stops();
    s.safety_interventions = controller_->safety().interventions();
    s.blocked = controller_->safety().blocked_episodes();
  }
  return s;
}

}  // namespace lrnav::fw
