// SPDX-License-Identifier: MIT
// Evaluation tool (not a test): open-loop drives down every corridor of the given worlds with
// the production perception at the controller's frame rate (tests/explore/distance_drive.h).
//   distance_drive [WORLD.toml|builtin ...] [key=value ...] [-csv FILE]
// keys: rate_hz speed_mps side_probe_m yaw_wobble_deg odom_scale seed gate (0/1), and the
// perception's distance settings: ttc_by_travel (0/1) ttc_correlation valid_sd valid_rel et_noise
// expansion push_spacing_m min_baseline_m max_baseline_m max_baseline_s window_sd window_scale refine
// refine_near refine_near_m
// Prints per world and in total: drives, real/false ends, and per bin of true distance the
// median bias, median relative error, 10th percentile of estimate/truth and the share < 2 m.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "drivers/sim/world_toml.h"
#include "tests/explore/distance_drive.h"

namespace {

bool set_option(lrnav::test::DriveOptions& o, const char* kv) {
  const char* eq = std::strchr(kv, '=');
  if (eq == nullptr) return false;
  const std::string k(kv, static_cast<size_t>(eq - kv));
  const double v = std::atof(eq + 1);
  const float f = static_cast<float>(v);
  if (k == "rate_hz") o.rate_hz = v;
  else if (k == "speed_mps") o.speed_mps = v;
  else if (k == "side_probe_m") o.side_probe_m = v;
  else if (k == "yaw_wobble_deg") o.yaw_wobble_deg = v;
  else if (k == "odom_scale") o.odom_scale = v;
  else if (k == "seed") o.seed = static_cast<uint64_t>(v);
  else if (k == "gate") o.perception.gate_enabled = v != 0.0;
  else if (k == "rel_sd") o.ttc_rel_sd = v;
  else if (k == "probe_full_reset") o.probe_full_reset = v != 0.0;
  else if (k == "min_speed") o.perception.ttc_min_speed_mps = f;
  else if (k == "ttc_by_travel") o.perception.ttc_by_travel = v != 0.0;
  else if (k == "ttc_correlation") o.perception.ttc_correlation = f;
  else if (k == "valid_sd") o.perception.distance_valid_sd_m = f;
  else if (k == "valid_rel") o.perception.distance_valid_rel = f;
  else if (k == "et_noise") o.perception.end_wall.et_noise = f;
  else if (k == "sd_floor") o.perception.end_wall.expansion_sd_floor = f;
  else if (k == "expansion") o.perception.end_wall.expansion = f;
  else if (k == "push_spacing_m") o.perception.end_wall.push_spacing_m = f;
  else if (k == "min_baseline_m") o.perception.end_wall.min_baseline_m = f;
  else if (k == "max_baseline_m") o.perception.end_wall.max_baseline_m = f;
  else if (k == "max_baseline_s") o.perception.end_wall.max_baseline_s = f;
  else if (k == "window_sd") o.perception.end_wall.window_sd = f;
  else if (k == "window_scale") o.perception.end_wall.window_scale = f;
  else if (k == "refine") o.perception.end_wall.refine = static_cast<int>(v);
  else if (k == "refine_near") o.perception.end_wall.refine_near = static_cast<int>(v);
  else if (k == "refine_near_m") o.perception.end_wall.refine_near_m = f;
  else return false;
  return true;
}

void print_bins(const char* name, const lrnav::test::DriveResult& r) {
  std::printf("%-12s drives=%d real_ends=%d false_ends=%d no_end=%d frames=%d", name, r.drives, r.real_ends,
              r.false_ends, r.no_end, r.frames);
  if (!r.false_end_truth_m.empty()) {
    std::printf(" false_at=");
    for (double d : r.false_end_truth_m) std::printf("%.1f ", d);
  }
  std::printf("\n");
  for (const auto& b : r.bins) {
    if (b.frames == 0 && b.invalid == 0) continue;
    std::printf("   %4.0f-%-4.0f m: n=%5d invalid=%5d bias=%+6.2f m  med|rel|=%5.1f%%  p10(est/true)=%.2f  <2m=%5.1f%%\n",
                b.lo, b.hi, b.frames, b.invalid, b.bias_m, 100.0 * b.median_abs_rel, b.p10_ratio,
                100.0 * b.below_2m);
  }
}

}  // namespace

int main(int argc, char** argv) {
  lrnav::test::DriveOptions o;
  std::vector<lrnav::sim::World> worlds;
  const char* csv = nullptr;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "-csv") == 0 && i + 1 < argc) {
      csv = argv[++i];
      continue;
    }
    if (std::strchr(argv[i], '=') != nullptr) {
      if (!set_option(o, argv[i])) {
        std::fprintf(stderr, "distance_drive: unknown option %s\n", argv[i]);
        return 2;
      }
      continue;
    }
    if (std::strcmp(argv[i], "builtin") == 0) {
      worlds.push_back(lrnav::sim::default_world());
      continue;
    }
    lrnav::sim::World w;
    std::string err;
    if (!lrnav::sim::load_world_file(argv[i], w, err)) {
      std::fprintf(stderr, "%s\n", err.c_str());
      return 2;
    }
    worlds.push_back(w);
  }
  if (worlds.empty()) worlds.push_back(lrnav::sim::default_world());
  lrnav::test::DriveSamples all;
  lrnav::test::DriveResult total;
  for (const auto& w : worlds) {
    const auto r = lrnav::test::drive_world(w, o, &all);
    if (!r.error.empty()) {
      std::fprintf(stderr, "%s: %s\n", w.name.c_str(), r.error.c_str());
      return 2;
    }
    print_bins(w.name.c_str(), r);
    total.drives += r.drives;
    total.real_ends += r.real_ends;
    total.false_ends += r.false_ends;
    total.no_end += r.no_end;
    total.frames += r.frames;
  }
  total.bins = lrnav::test::bin_samples(all);
  print_bins("total", total);
  if (csv != nullptr) {
    std::FILE* f = std::fopen(csv, "w");
    if (f == nullptr) {
      std::fprintf(stderr, "distance_drive: cannot write %s\n", csv);
      return 2;
    }
    std::fprintf(f, "drive,truth_m,est_m,valid,ttc_m,e,e_sd,e_b\n");
    for (size_t i = 0; i < all.truth.size(); ++i)
      std::fprintf(f, "%d,%.3f,%.3f,%d,%.3f,%.5f,%.5f,%.3f\n", all.drive[i], static_cast<double>(all.truth[i]),
                   static_cast<double>(all.est[i]), all.valid[i], static_cast<double>(all.ttc[i]),
                   static_cast<double>(all.e[i]), static_cast<double>(all.e_sd[i]), static_cast<double>(all.e_b[i]));
    std::fclose(f);
  }
  return 0;
}
