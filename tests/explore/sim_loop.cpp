// SPDX-License-Identifier: MIT
#include "tests/explore/sim_loop.h"

#include <cmath>
#include <cstdio>
#include <memory>

#include "core/histogram.h"
#include "drivers/sim/render.h"
#include "drivers/sim/score.h"
#include "drivers/sim/sim_camera.h"
#include "hal/clock.h"
#include "hal/log.h"

namespace lrnav::test {

namespace {
constexpr double kPi = 3.14159265358979323846;

double wrap180(double a) {
  a = std::fmod(a + 180.0, 360.0);
  if (a < 0) a += 360.0;
  return a - 180.0;
}

class StderrLog final : public hal::Log {
 public:
  void write(hal::LogLevel, const char* component, const char* message) override {
    std::fprintf(stderr, "[%s] %s\n", component, message);
  }
};
}  // namespace

TruthPerception::TruthPerception(const sim::SimBase& base, const sim::WallMap& map, uint64_t seed)
    : base_(base), map_(map), rng_(seed * 2654435761u + 1) {}

double TruthPerception::gauss() {
  auto u = [&] {
    rng_ ^= rng_ << 13; rng_ ^= rng_ >> 7; rng_ ^= rng_ << 17;
    return (static_cast<double>(rng_ >> 11) + 0.5) / 9007199254740992.0;
  };
  const double a = u(), b = u();
  return std::sqrt(-2.0 * std::log(a)) * std::cos(2.0 * kPi * b);
}

fw::PerceptionSample TruthPerception::process(const NavFrame& frame, int64_t, float) {
  fw::PerceptionSample s;
  Histogram<256> hist;
  for (uint8_t v : frame.px) hist.add(v);
  s.entropy = entropy_bits(hist);
  s.valid = true;
  const sim::Pose& p = base_.truth();
  const double axis = std::round(p.yaw_deg / 90.0) * 90.0;
  const double heading = wrap180(p.yaw_deg - axis);
  if (std::fabs(heading) > max_heading_deg) return s;  // valid frame, no corridor estimate
  s.heading_valid = true;
  s.heading_deg = static_cast<float>(heading + heading_sigma_deg * gauss());
  s.heading_raw_deg = s.heading_deg;
  const double yaw = p.yaw_deg * kPi / 180.0, ax = axis * kPi / 180.0;
  const double cx = p.x_m + 0.15 * std::sin(yaw), cz = p.z_m + 0.15 * std::cos(yaw);
  const sim::RayHit hit = map_.cast(static_cast<float>(cx), static_cast<float>(cz),
                                    static_cast<float>(std::sin(ax)), static_cast<float>(std::cos(ax)));
  if (hit.segment >= 0) {
    s.distance_valid = true;
    s.distance_m = static_cast<float>(hit.t * (1.0 + distance_sigma * gauss()));
  }
  if (lateral) s.lateral_valid = truth_lateral(map_, p, s.lateral_m, s.width_m);
  return s;
}

bool truth_lateral(const sim::WallMap& map, const sim::Pose& p, float& lateral_m, float& width_m) {
  const double axis = std::round(p.yaw_deg / 90.0) * 90.0;
  const double ax = axis * kPi / 180.0;
  // Right of the axis is (cos ax, -sin ax) in (x, z).
  const sim::RayHit r = map.cast(static_cast<float>(p.x_m), static_cast<float>(p.z_m),
                                 static_cast<float>(std::cos(ax)), static_cast<float>(-std::sin(ax)));
  const sim::RayHit l = map.cast(static_cast<float>(p.x_m), static_cast<float>(p.z_m),
                                 static_cast<float>(-std::cos(ax)), static_cast<float>(std::sin(ax)));
  if (r.segment < 0 || l.segment < 0 || r.t + l.t >= 4.0f) return false;
  width_m = r.t + l.t;
  lateral_m = 0.5f * (l.t - r.t);
  return true;
}

LoopResult run_loop(const sim::World& world, const LoopOptions& opt) {
  LoopResult res;
  sim::WallMap map;
  map.build(world.corridors);
  sim::BaseParams bp;
  bp.seed = opt.seed;
  sim::SimBase base(map, world.start, bp);
  sim::Renderer renderer;
  sim::RenderOptions ro;
  ro.seed = opt.seed;
  renderer.init(world, map, sim::CameraModel{}, ro);
  hal::ManualClock clock;
  clock.set_us(1'000'000);
  sim::SimCamera camera(renderer, base, clock, 30.0);
  std::unique_ptr<fw::PerceptionStage> stage;
  if (opt.truth_perception) {
    auto t = std::make_unique<TruthPerception>(base, map, opt.seed);
    t->lateral = opt.lateral;
    stage = std::move(t);
  } else if (Status s = fw::make_core_perception(stage, opt.perception, default_calibration()); !s) {
    res.error = "no production perception in this build";
    return res;
  }
  hal::NullLog null_log;
  StderrLog err_log;
  hal::Log& log = opt.verbose ? static_cast<hal::Log&>(err_log) : static_cast<hal::Log&>(null_log);
  fw::Controller ctl(camera, base, clock, log, *stage);
  if (Status s = ctl.init(opt.controller); !s) {
    res.error = "controller init failed";
    return res;
  }
  if (Status s = ctl.start(); !s) {
    res.error = "controller start failed";
    return res;
  }
  sim::Scorer scorer;
  scorer.init(map);
  const int64_t t0 = clock.now_us();
  const int64_t t_end = t0 + static_cast<int64_t>(opt.minutes * 60e6);
  std::FILE* trace = opt.trace_csv != nullptr ? std::fopen(opt.trace_csv, "w") : nullptr;
  if (trace != nullptr)
    std::fprintf(trace, "t_s,x_m,z_m,yaw_deg,v,w_dps,state,heading,dist,entropy,valid,clear,lat_valid,lat,width,"
                        "true_lat_valid,true_lat,true_width,true_heading,lat_known,lat_f,width_f,reason,true_ahead,h_corr,h_wall,end_ok,end_n,fs\n");
  uint32_t seen_collisions = 0;
  double last_near = -100.0;
  while (clock.now_us() < t_end) {
    ctl.tick();
    scorer.observe(base.footprint());
    const auto& tel = ctl.telemetry();
    const double ts = static_cast<double>(clock.now_us() - t0) * 1e-6;
    const sim::Pose& tp = base.truth();
    const double clear = map.clearance(base.footprint());
    if (trace != nullptr) {
      float tl = 0.0f, tw = 0.0f;
      const bool tv = truth_lateral(map, tp, tl, tw);
      std::fprintf(trace, "%.3f,%.3f,%.3f,%.2f,%.3f,%.1f,%s,%.2f,%.2f,%.3f,%d,%.3f,%d,%.3f,%.3f,%d,%.3f,%.3f,%.2f,%d,%.3f,%.3f,%s,%.2f,%.3f,%.3f,%d,%d,%.3f\n", ts,
                   tp.x_m, tp.z_m, tp.yaw_deg, static_cast<double>(tel.cmd.v_mps),
                   static_cast<double>(tel.cmd.w_radps) * 57.29578, explore::state_name(tel.state),
                   static_cast<double>(tel.perception.heading_deg), static_cast<double>(tel.perception.distance_m),
                   static_cast<double>(tel.perception.entropy), tel.perception.valid ? 1 : 0, clear,
                   tel.perception.lateral_valid ? 1 : 0, static_cast<double>(tel.perception.lateral_m),
                   static_cast<double>(tel.perception.width_m), tv ? 1 : 0, static_cast<double>(tl),
                   static_cast<double>(tw), wrap180(tp.yaw_deg - std::round(tp.yaw_deg / 90.0) * 90.0),
                   ctl.explorer().lateral_known() ? 1 : 0, static_cast<double>(ctl.explorer().lateral_m()),
                   static_cast<double>(ctl.explorer().width_m()), explore::reason_name(tel.reason),
                   static_cast<double>(map.cast(static_cast<float>(tp.x_m), static_cast<float>(tp.z_m),
                                                static_cast<float>(std::sin(tp.yaw_deg * kPi / 180.0)),
                                                static_cast<float>(std::cos(tp.yaw_deg * kPi / 180.0))).t),
                   static_cast<double>(ctl.explorer().corridor_entropy()),
                   static_cast<double>(ctl.explorer().wall_entropy()), ctl.explorer().end_consistent() ? 1 : 0,
                   ctl.explorer().end_samples(), ctl.explorer().follow_travel_m());
    }
    if (base.collisions() != seen_collisions || (clear < 0.15 && ts - last_near > 5.0)) {
      char buf[200];
      std::snprintf(buf, sizeof buf, "t=%.1f %s x=%.2f z=%.2f yaw=%.1f state=%s clear=%.3f\n", ts,
                    base.collisions() != seen_collisions ? "COLLISION" : "near", tp.x_m, tp.z_m, tp.yaw_deg,
                    explore::state_name(tel.state), clear);
      res.events += buf;
      seen_collisions = base.collisions();
      last_near = ts;
    }
    if (!ctl.telemetry().motion_allowed) ++res.gated_ticks;
    const int64_t next = ctl.next_tick_us();
    clock.sleep_until_us(next > clock.now_us() ? next : clock.now_us() + 1000);
  }
  if (trace != nullptr) std::fclose(trace);
  ctl.stop();
  const auto& st = ctl.explorer().stats();
  res.sim_s = static_cast<double>(clock.now_us() - t0) * 1e-6;
  res.coverage = scorer.coverage();
  res.min_clearance_m = scorer.min_clearance_m();
  res.distance_m = scorer.distance_m();
  res.collisions = base.collisions();
  res.corridors_visited = scorer.corridors_visited();
  res.corridors = static_cast<int>(world.corridors.size());
  res.ends = st.ends;
  res.turns = st.turns;
  res.dead_ends = st.dead_ends;
  res.recoveries = st.recoveries;
  res.scans = st.scans;
  res.transitions = st.transitions;
  res.protective_stops = ctl.safety().protective_stops();
  res.blocked = st.blocked;
  return res;
}

}  // namespace lrnav::test
