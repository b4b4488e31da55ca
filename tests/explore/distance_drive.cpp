// SPDX-License-Identifier: MIT
#include "tests/explore/distance_drive.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/frame.h"
#include "drivers/sim/render.h"
#include "drivers/sim/wall_map.h"
#include "firmware/explorer_input.h"
#include "firmware/perception_stage.h"
#include "core/corridor_geometry.h"

namespace lrnav::test {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::array<double, 6> kEdges = {0.0, 2.0, 4.0, 6.0, 10.0, 30.0};

double quantile(std::vector<double>& v, double q) {
  if (v.empty()) return 0.0;
  const size_t k = static_cast<size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

struct Start {
  double x, z, yaw_deg;
};

// Start poses: each corridor's centre line, at both ends, facing along its long axis.
std::vector<Start> starts_of(const sim::World& w, const sim::WallMap& map) {
  std::vector<Start> out;
  constexpr double kInset = 0.45;  // footprint centre from the corridor's short edge
  for (const sim::Rect& r : w.corridors) {
    if (r.along_z()) {
      const double cx = 0.5 * (r.x0 + r.x1);
      out.push_back({cx, r.z0 + kInset, 0.0});
      out.push_back({cx, r.z1 - kInset, 180.0});
    } else {
      const double cz = 0.5 * (r.z0 + r.z1);
      out.push_back({r.x0 + kInset, cz, 90.0});
      out.push_back({r.x1 - kInset, cz, -90.0});
    }
  }
  std::vector<Start> on;
  for (const Start& s : out)
    if (map.on_floor(s.x, s.z)) on.push_back(s);
  return on;
}

}  // namespace

std::array<DistanceBin, 5> bin_samples(const DriveSamples& s) {
  std::array<DistanceBin, 5> bins{};
  for (size_t b = 0; b < bins.size(); ++b) {
    DistanceBin& bin = bins[b];
    bin.lo = kEdges[b];
    bin.hi = kEdges[b + 1];
    std::vector<double> err, rel, ratio;
    int below = 0;
    for (size_t i = 0; i < s.truth.size(); ++i) {
      const double t = s.truth[i];
      if (!(t >= bin.lo && t < bin.hi)) continue;
      if (s.valid[i] == 0) {
        ++bin.invalid;
        continue;
      }
      const double e = s.est[i];
      err.push_back(e - t);
      rel.push_back(std::fabs(e - t) / t);
      ratio.push_back(e / t);
      if (e < 2.0) ++below;
    }
    bin.frames = static_cast<int>(err.size());
    if (bin.frames == 0) continue;
    bin.bias_m = quantile(err, 0.5);
    bin.median_abs_rel = quantile(rel, 0.5);
    bin.p10_ratio = quantile(ratio, 0.1);
    bin.below_2m = static_cast<double>(below) / static_cast<double>(bin.frames);
  }
  return bins;
}

DriveResult drive_world(const sim::World& world, const DriveOptions& opt) { return drive_world(world, opt, nullptr); }

DriveResult drive_world(const sim::World& world, const DriveOptions& opt, DriveSamples* samples) {
  DriveResult res;
  res.world = world.name;
  sim::WallMap map;
  map.build(world.corridors);
  sim::Renderer renderer;
  sim::RenderOptions ro;
  ro.seed = opt.seed;
  const sim::CameraModel cam{};
  renderer.init(world, map, cam, ro);
  // The production pipeline as the controller's stage wraps it (firmware/perception_stage.cpp),
  // without the lateral geometry, which the distance does not use.
  auto stage = std::make_unique<Perception<LRNAV_FRAME_W, LRNAV_FRAME_H>>();
  Calibration cal = default_calibration();
  if (opt.ttc_rel_sd >= 0.0) cal.rel_sd[index_of(MeasureId::dist_ttc)] = static_cast<float>(opt.ttc_rel_sd);
  if (Status s = stage->init(opt.perception, cal); !s) {
    res.error = "perception init failed";
    return res;
  }
  DriveSamples local;
  DriveSamples& smp = samples != nullptr ? *samples : local;
  const size_t first_sample = smp.truth.size();
  const double dt = 1.0 / opt.rate_hz;
  NavFrame frame;
  uint64_t drive_no = 0;
  for (const Start& st : starts_of(world, map)) {
    const double axis = st.yaw_deg * kPi / 180.0;
    const double ax = std::sin(axis), az = std::cos(axis);
    auto ahead = [&](double x, double z) {
      const sim::RayHit h = map.cast(static_cast<float>(x), static_cast<float>(z), static_cast<float>(ax),
                                     static_cast<float>(az));
      return h.segment >= 0 ? static_cast<double>(h.t) : 1e9;
    };
    double x = st.x, z = st.z;
    if (ahead(x + cam.forward_m * ax, z + cam.forward_m * az) < opt.min_start_ahead_m) continue;
    ++res.drives;
    ++drive_no;
    stage->reset();
    renderer.reset(opt.seed * 1000 + drive_no);
    double v = 0.0, t = 0.0, travel = 0.0, next_probe = opt.side_probe_m;
    const double phase = 0.7 * static_cast<double>(drive_no);
    int under = 0;
    bool ended = false;
    for (int k = 0; k < 200000 && !ended; ++k) {
      const double yaw = st.yaw_deg + opt.yaw_wobble_deg * std::sin(2.0 * kPi * t / opt.yaw_period_s + phase);
      const double yr = yaw * kPi / 180.0;
      const double cx = x + cam.forward_m * std::sin(yr), cz = z + cam.forward_m * std::cos(yr);
      const double truth = ahead(cx, cz);
      if (truth < 0.6) {
        ++res.no_end;
        break;
      }
      renderer.render(cx, cz, yaw, frame);
      const int64_t t_us = 1'000'000 + static_cast<int64_t>(std::llround(t * 1e6));
      const PerceptionOutput& po = stage->process(frame, t_us, static_cast<float>(v * opt.odom_scale));
      const explore::Percept p = fw::explorer_percept(fw::make_perception_sample(po, CorridorGeometry{}), true);
      smp.truth.push_back(static_cast<float>(truth));
      smp.est.push_back(p.distance_m);
      smp.valid.push_back(p.valid && p.distance_valid ? 1 : 0);
      smp.ttc.push_back(po.dist_valid[0] ? po.dist_m[0] : -1.0f);
      smp.e.push_back(po.expansion);
      smp.e_sd.push_back(po.expansion_sd);
      smp.e_b.push_back(po.expansion_valid ? po.expansion_baseline_m : 0.0f);
      smp.drive.push_back(static_cast<int>(drive_no));
      ++res.frames;
      // The explorer's end detection.
      if (p.valid && p.distance_valid && p.distance_m <= static_cast<float>(opt.stop_distance_m)) ++under;
      else under = 0;
      if (under >= opt.end_confirm_frames) {
        if (truth > opt.false_end_m) {
          ++res.false_ends;
          res.false_end_truth_m.push_back(truth);
        } else {
          ++res.real_ends;
        }
        ended = true;
        break;
      }
      // Speed: the explorer's slow zone before the stop distance, its acceleration limit.
      double frac = 1.0;
      if (p.valid && p.distance_valid && opt.slow_zone_m > 0.0)
        frac = std::clamp((p.distance_m - opt.stop_distance_m) / opt.slow_zone_m, opt.min_speed_frac, 1.0);
      const double v_want = opt.speed_mps * frac;
      v = v < v_want ? std::min(v_want, v + opt.accel_mps2 * dt) : std::max(v_want, v - opt.accel_mps2 * dt);
      // A side probe: stop, and perception starts afresh (the controller resets it when
      // the explorer re-enters follow).
      if (opt.side_probe_m > 0.0 && travel >= next_probe) {
        next_probe = travel + opt.side_probe_m;
        const bool far = !(p.valid && p.distance_valid) || p.distance_m >= static_cast<float>(opt.probe_min_end_m);
        if (far) {
          v = 0.0;
          if (opt.probe_full_reset) stage->reset();
          else stage->reset_heading();
          under = 0;
        }
      }
      x += v * dt * std::sin(yr);
      z += v * dt * std::cos(yr);
      travel += v * dt;
      t += dt;
    }
  }
  DriveSamples mine;
  mine.truth.assign(smp.truth.begin() + static_cast<std::ptrdiff_t>(first_sample), smp.truth.end());
  mine.est.assign(smp.est.begin() + static_cast<std::ptrdiff_t>(first_sample), smp.est.end());
  mine.valid.assign(smp.valid.begin() + static_cast<std::ptrdiff_t>(first_sample), smp.valid.end());
  mine.ttc.assign(smp.ttc.begin() + static_cast<std::ptrdiff_t>(first_sample), smp.ttc.end());
  res.bins = bin_samples(mine);
  return res;
}

}  // namespace lrnav::test
