// SPDX-License-Identifier: MIT
// lrnav bench: the per-stage cost of the real per-frame path (issue 7 item 4), beside the
// dissertation's Table 8.1 (section 8.4: 3.65 ms a fully processed frame, 0.28 ms a gated one).
//
//   lrnav bench [--frames DIR | --synthetic] [--json] [--passes N] [--max-frames N]
//   lrnav bench --callgrind-mode full|gated [--frames DIR] [--count N]
//
// Frames: DIR (any size the image reader accepts; decimated from the source size like the
// camera path), else drive_00c of the shared render set when present ($LRNAV_SHARED_DIR or
// /work/shared), else synthetic 160x120 frames rendered in memory. Each stage is run on every
// frame (the measures are called directly, the same functions Perception::process calls) and
// timed; medians and 99th percentiles are over all frames and passes. Instructions per call
// come from the CPU's counter (perf_event_open, PERF_COUNT_HW_INSTRUCTIONS, user space only)
// when the kernel allows it, "n/a" otherwise.
//
// --callgrind-mode runs `count` frames through lrnav_bench_full_frame (Perception::process with
// the gate off + geometry) or lrnav_bench_gated_frame (a gated Perception::process) only, for
//   valgrind --tool=callgrind --toggle-collect=lrnav_bench_full_frame lrnav bench --callgrind-mode full
// (tests/budget/check_budget.sh).
#include <linux/perf_event.h>
#include <sys/ioctl.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "core/calibration.h"
#include "core/decimate.h"
#include "core/end_wall_ttc.h"
#include "core/explorer.h"
#include "core/frame_entropy.h"
#include "core/frame_stats.h"
#include "core/gate.h"
#include "core/kalman_filter.h"
#include "core/measure_entropy.h"
#include "core/measure_entropy_diff.h"
#include "core/measure_jeffrey.h"
#include "core/measure_lights.h"
#include "core/measure_phase.h"
#include "core/phase_slice_sum.h"
#include "core/measure_symmetry.h"
#include "core/measure_vanishing_point.h"
#include "core/perception.h"
#include "core/scheduler.h"
#include "drivers/file/frame_dir.h"
#include "drivers/file/image_file.h"
#include "firmware/args.h"
#include "firmware/commands.h"
#include "firmware/explorer_input.h"
#include "firmware/geometry_stage.h"

namespace lrnav::fw {

using BenchPerception = Perception<NavFrame::kWidth, NavFrame::kHeight>;

// Frame interval fed to the per-frame path: the render set's drives are 4 frames per second at
// 0.4 m/s (meta.json), one frame every 0.1 m, so the distance measures see the speed they are
// told. (A 30 Hz clock on these frames would tell them the robot moves 7.5x faster than
// 0.4 m/s: the filter then believes the end wall is near and the end-wall TTC works on
// windows the size of the frame.)
inline constexpr int64_t kBenchFrameUs = 250000;

// The state the callgrind regions work on (static: Perception is large).
struct BenchRegionCtx {
  BenchPerception per;
  FloorHomography floor{};
  GeometryParams gparams{};
  const NavFrame* frames = nullptr;
  size_t n = 0;
  int64_t t_us = 0;
  float sink = 0.0f;
};

}  // namespace lrnav::fw

// One fully processed frame: the eight measures, fusion, filter (Perception::process, gate off)
// and the three-line geometry. Not inlined: callgrind collects exactly this function.
extern "C" __attribute__((noinline)) void lrnav_bench_full_frame(lrnav::fw::BenchRegionCtx* c, size_t k) {
  const lrnav::NavFrame& f = c->frames[k % c->n];
  c->t_us += lrnav::fw::kBenchFrameUs;
  const lrnav::PerceptionOutput& o = c->per.process(f, c->t_us, 0.4f);
  const lrnav::CorridorGeometry g = lrnav::fw::compute_geometry(f, o, c->floor, c->gparams);
  c->sink += o.heading_deg + g.vp_x;
}

// One frame the gate skips (the same frame again): entropy, gate, history push, prediction.
extern "C" __attribute__((noinline)) void lrnav_bench_gated_frame(lrnav::fw::BenchRegionCtx* c, size_t) {
  c->t_us += lrnav::fw::kBenchFrameUs;
  const lrnav::PerceptionOutput& o = c->per.process(c->frames[0], c->t_us, 0.4f);
  c->sink += o.gated ? 1.0f : 0.0f;
}

namespace lrnav::fw {
namespace {

using Clock = std::chrono::steady_clock;

// ---- sources --------------------------------------------------------------------------------

struct Source {
  std::vector<uint8_t> px;
  int w = 0, h = 0;
  GreyView view() const { return GreyView{px.data(), w, h, w, 1}; }
};

// A corridor-like 160x120 frame: darker floor and ceiling converging on a vanishing point,
// bright ceiling lights, a texture that expands with k (the robot moving forward).
Source synthetic_source(int k) {
  Source s;
  s.w = 160;
  s.h = 120;
  s.px.resize(static_cast<size_t>(s.w * s.h));
  const double scale = 1.0 + 0.004 * k, vx = 79.5 + 6.0 * std::sin(0.05 * k), vy = 59.5;
  for (int j = 0; j < s.h; ++j)
    for (int i = 0; i < s.w; ++i) {
      const double u = (i - vx) / scale, v = (j - vy) / scale;
      double val = 120 + 40 * std::sin(0.15 * u + 0.9) * std::cos(0.11 * v) + 25 * std::sin(0.07 * u - 0.09 * v);
      if (std::fabs(v) > 0.45 * std::fabs(u)) val *= v > 0 ? 0.7 : 0.85;        // floor, ceiling
      if (v < -8 && std::fmod(std::fabs(u / (v == 0 ? 1 : v)) * 9.0 + std::fabs(v) * 0.1, 3.0) < 0.4) val = 250;
      s.px[static_cast<size_t>(j * s.w + i)] = static_cast<uint8_t>(std::clamp(std::lround(val), 0L, 255L));
    }
  return s;
}

std::string default_frames_dir() {
  std::vector<std::string> roots;
  if (const char* e = std::getenv("LRNAV_SHARED_DIR"); e && *e) roots.emplace_back(e);
  roots.emplace_back("/work/shared");
  for (const std::string& r : roots) {
    const std::string d = r + "/datasets/corridor-renders/drive_00c";
    std::error_code ec;
    if (std::filesystem::is_directory(d, ec)) return d;
  }
  return {};
}

bool load_sources(const std::string& dir, size_t max_frames, std::vector<Source>& out, std::string& what,
                  std::string& err) {
  out.clear();
  if (dir.empty()) {
    for (size_t k = 0; k < std::min<size_t>(max_frames, 120); ++k) out.push_back(synthetic_source(static_cast<int>(k)));
    what = "synthetic 160x120 frames rendered in memory";
    return true;
  }
  std::vector<std::string> files;
  if (!drv::list_frame_files(dir, files, err).ok()) return false;
  if (files.empty()) {
    err = dir + ": no image files (*.pgm, *.jpg, *.jpeg)";
    return false;
  }
  if (files.size() > max_frames) files.resize(max_frames);
  for (const std::string& f : files) {
    drv::GreyImage img;
    std::string e;
    if (!drv::read_image(f, NavFrame::kWidth, NavFrame::kHeight, img, e).ok()) {
      std::fprintf(stderr, "lrnav bench: %s (skipped)\n", e.c_str());
      continue;
    }
    Source s;
    s.w = img.width;
    s.h = img.height;
    s.px = std::move(img.px);
    out.push_back(std::move(s));
  }
  if (out.size() < 2) {
    err = dir + ": fewer than two readable frames";
    return false;
  }
  what = dir;
  return true;
}

// ---- instruction counter ----------------------------------------------------------------------

class InsnCounter {
 public:
  InsnCounter() {
    perf_event_attr a{};
    a.type = PERF_TYPE_HARDWARE;
    a.size = sizeof a;
    a.config = PERF_COUNT_HW_INSTRUCTIONS;
    a.disabled = 1;
    a.exclude_kernel = 1;
    a.exclude_hv = 1;
    fd_ = static_cast<int>(syscall(SYS_perf_event_open, &a, 0, -1, -1, 0));
    if (fd_ < 0) why_ = errno == ENOENT || errno == EOPNOTSUPP ? "no hardware instruction counter on this CPU/VM"
                  : errno == EACCES || errno == EPERM    ? "perf_event_open not permitted (perf_event_paranoid)"
                                                         : std::strerror(errno);
    if (fd_ >= 0) {
      ioctl(fd_, PERF_EVENT_IOC_RESET, 0);
      ioctl(fd_, PERF_EVENT_IOC_ENABLE, 0);
      if (read_count() == 0) {  // counting but never counts (some VMs): treat as unavailable
        volatile int x = 0;
        for (int i = 0; i < 1000; ++i) x = x + i;
        if (read_count() == 0) { close(fd_); fd_ = -1; why_ = "the instruction counter does not count"; }
      }
    }
  }
  ~InsnCounter() { if (fd_ >= 0) close(fd_); }
  InsnCounter(const InsnCounter&) = delete;
  InsnCounter& operator=(const InsnCounter&) = delete;
  bool ok() const { return fd_ >= 0; }
  const char* why() const { return why_; }
  uint64_t read_count() const {
    uint64_t v = 0;
    if (fd_ < 0 || ::read(fd_, &v, sizeof v) != static_cast<ssize_t>(sizeof v)) return 0;
    return v;
  }
 private:
  int fd_ = -1;
  const char* why_ = "";
};

// ---- statistics ------------------------------------------------------------------------------

struct Stage {
  const char* key;       // JSON key
  const char* label;     // table label
  const char* paper;     // Table 8.1 line it corresponds to ("" none)
  double paper_ms;       // its time, ms (< 0: none)
  std::vector<double> us;
  std::vector<double> insn;
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = p * static_cast<double>(v.size() - 1);
  const size_t i = static_cast<size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1.0 - f) + v[i + 1] * f : v[i];
}

// Times `reps` calls of fn (one sample = mean per call) and counts instructions per call.
template <class Fn>
void sample(Stage& s, const InsnCounter& ic, int reps, Fn&& fn) {
  const uint64_t i0 = ic.read_count();
  const auto t0 = Clock::now();
  for (int r = 0; r < reps; ++r) fn();
  const auto t1 = Clock::now();
  const uint64_t i1 = ic.read_count();
  s.us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count() / reps);
  if (ic.ok()) s.insn.push_back(static_cast<double>(i1 - i0) / reps);
}

struct NoopCtx { uint32_t n = 0; };
void noop_task(void* ctx, int64_t) { static_cast<NoopCtx*>(ctx)->n++; }
class SteadyTime final : public sched::TimeSource {
 public:
  int64_t now_us() const override {
    return std::chrono::duration_cast<std::chrono::microseconds>(Clock::now().time_since_epoch()).count();
  }
};

template <class T>
void keep(const T& v) { asm volatile("" : : "g"(&v) : "memory"); }

bool floor_for(float hfov, FloorHomography& floor, std::string& err) {
  GeometryOptions g;
  g.hfov_deg = hfov;
  return camera_floor_homography(g, floor, err);
}

int callgrind_mode(const std::string& mode, const std::vector<NavFrame>& frames, size_t count) {
  static BenchRegionCtx c;
  PerceptionConfig cfg;
  std::string err;
  if (!floor_for(cfg.hfov_deg, c.floor, err)) {
    std::fprintf(stderr, "lrnav bench: %s\n", err.c_str());
    return 2;
  }
  c.frames = frames.data();
  c.n = frames.size();
  if (mode == "full") {
    cfg.gate_enabled = false;
    if (!c.per.init(cfg, default_calibration()).ok()) return 2;
    // Warm-up outside the collected function: frame history, previous frame.
    for (size_t k = 0; k < std::min<size_t>(8, frames.size()); ++k) {
      c.t_us += kBenchFrameUs;
      (void)c.per.process(frames[k], c.t_us, 0.4f);
    }
    for (size_t k = 0; k < count; ++k) lrnav_bench_full_frame(&c, k + 8);
  } else {
    cfg.gate_max_skips = 0;
    if (!c.per.init(cfg, default_calibration()).ok()) return 2;
    (void)c.per.process(frames[0], 0, 0.4f);  // the gate's reference
    for (size_t k = 0; k < count; ++k) lrnav_bench_gated_frame(&c, k);
    if (!c.per.output().gated) {
      std::fprintf(stderr, "lrnav bench: the repeated frame was not gated\n");
      return 1;
    }
  }
  std::printf("callgrind-mode %s: %zu frames (sink %.3f)\n", mode.c_str(), count, static_cast<double>(c.sink));
  return 0;
}

void json_num(std::FILE* f, double v) {
  if (std::isfinite(v)) std::fprintf(f, "%.4g", v);
  else std::fputs("null", f);
}

}  // namespace

int cmd_bench(int argc, char** argv) {
  Args a("bench", "[options]");
  a.option("--frames", "DIR", "frames to run (default: drive_00c of the shared render set, else synthetic)");
  a.flag("--json", "print one JSON object instead of the table");
  a.flag("--synthetic", "use the synthetic frames even when the render set is present");
  a.option("--passes", "N", "passes over the frames", "5");
  a.option("--max-frames", "N", "use at most this many frames of DIR", "200");
  a.option("--callgrind-mode", "full|gated", "only run the per-frame path (for valgrind --tool=callgrind)");
  a.option("--count", "N", "frames in --callgrind-mode", "50");
  if (!a.parse(argc, argv)) return a.help_requested() ? 0 : 2;
  if (!a.positional().empty()) {
    std::fprintf(stderr, "lrnav bench: unexpected argument '%s' (see 'lrnav bench --help')\n",
                 a.positional()[0].c_str());
    return 2;
  }
  long passes = 0, max_frames = 0, count = 0;
  if (!a.get_int("--passes", 1, 1000000, passes) || !a.get_int("--max-frames", 2, 1000000, max_frames) ||
      !a.get_int("--count", 1, 1000000, count))
    return 2;
  const std::string cg = a.has("--callgrind-mode") ? a.value("--callgrind-mode") : "";
  if (!cg.empty() && cg != "full" && cg != "gated") {
    std::fprintf(stderr, "lrnav bench: --callgrind-mode must be 'full' or 'gated', not '%s'\n", cg.c_str());
    return 2;
  }

  if (a.has("--synthetic") && a.has("--frames")) {
    std::fprintf(stderr, "lrnav bench: --synthetic and --frames exclude each other\n");
    return 2;
  }
  const std::string dir = a.has("--frames") ? a.value("--frames") : a.has("--synthetic") ? "" : default_frames_dir();
  std::vector<Source> src;
  std::string what, err;
  if (!load_sources(dir, static_cast<size_t>(max_frames), src, what, err)) {
    std::fprintf(stderr, "lrnav bench: %s\n", err.c_str());
    return 2;
  }
  std::vector<NavFrame> frames(src.size());
  for (size_t k = 0; k < src.size(); ++k) {
    if (!decimate(src[k].view(), DecimateMode::area, frames[k]).ok()) {
      std::fprintf(stderr, "lrnav bench: frame %zu (%dx%d) cannot be decimated to %dx%d\n", k, src[k].w, src[k].h,
                   NavFrame::kWidth, NavFrame::kHeight);
      return 2;
    }
  }
  if (!cg.empty()) return callgrind_mode(cg, frames, static_cast<size_t>(count));

  // ---- the stages ----
  std::vector<Stage> st = {
      {"decimate", "Downsampling (area, source size -> 32x24)", "Downsampling", 0.18, {}, {}},
      {"entropy_gate", "Frame statistics + histogram + gate", "", -1, {}, {}},
      {"col_entropy", "Maximum entropy", "Maximum Entropy", 0.02, {}, {}},
      {"col_symmetry", "Maximum symmetry", "Maximum Symmetry", 0.16, {}, {}},
      {"col_phase", "Aggregate phase", "Aggregate Phase", 0.02, {}, {}},
      {"col_phase_slice", "Aggregate phase, slice sum (sec. 3.3)", "Aggregate Phase", 0.02, {}, {}},
      {"col_vp", "Vanishing point", "Vanishing point (self-similarity)", 1.5, {}, {}},
      {"col_lights", "Median of bright pixels", "Median of bright pixels", 1.39, {}, {}},
      {"dist_ttc", "Time-to-collision (end wall)", "Time-to-collision", 0.26, {}, {}},
      {"dist_entropy", "Entropy difference (from histogram)", "Entropy", 0.06, {}, {}},
      {"dist_jeffrey", "Jeffrey divergence (histograms)", "Jeffrey divergence", 0.02, {}, {}},
      {"filter", "Kalman filter (predict + update)", "", -1, {}, {}},
      {"geometry", "Three-line geometry", "", -1, {}, {}},
      {"explorer", "Explorer step", "", -1, {}, {}},
      {"scheduler", "Scheduler tick overhead (5 tasks)", "", -1, {}, {}},
  };
  enum { kDec, kGate, kEnt, kSym, kPha, kPhs, kVp, kLig, kTtc, kEd, kJef, kKf, kGeo, kExp, kSch };
  Stage full{"full", "Full frame (process, gate off + geometry)", "Total", 3.65, {}, {}};
  Stage gated{"gated", "Gated frame (process, gate skips)", "(rapid perception)", 0.28, {}, {}};

  InsnCounter ic;
  const PerceptionConfig pcfg{};
  const float hr = 0.5f * static_cast<float>(NavFrame::kHeight - 1);
  FloorHomography floor;
  if (!floor_for(pcfg.hfov_deg, floor, err)) {
    std::fprintf(stderr, "lrnav bench: %s\n", err.c_str());
    return 2;
  }
  static BenchPerception per_full, per_gated;
  PerceptionConfig cfull = pcfg, cgated = pcfg;
  cfull.gate_enabled = false;
  cgated.gate_max_skips = 0;
  if (!per_full.init(cfull, default_calibration()).ok() || !per_gated.init(cgated, default_calibration()).ok()) {
    std::fprintf(stderr, "lrnav bench: perception init failed\n");
    return 2;
  }
  static EndWallTtc<NavFrame::kWidth, NavFrame::kHeight> ew;
  KalmanFilter kf;
  explore::Explorer ex;
  if (!ex.init(explore::ExplorerConfig{}).ok()) return 2;
  sched::Scheduler sch;
  NoopCtx nctx;
  sched::TaskSpec tasks[5];
  const char* names[5] = {"camera", "explorer", "watchdog", "base", "stats"};
  for (int i = 0; i < 5; ++i) tasks[i] = sched::TaskSpec{names[i], noop_task, &nctx, 0.0f, 1000, static_cast<uint8_t>(i), i == 2};
  if (!sch.init(tasks, 5, 30000).ok()) return 2;
  const SteadyTime stime;
  const LightsParams lp = pcfg.lights;
  const EndWallParams ewp{};
  const GeometryParams gp{};
  int64_t t = 0;
  int gated_misses = 0;
  for (long pass = 0; pass < passes; ++pass) {
    per_full.reset();
    per_gated.reset();
    ew.reset();
    kf.reset();
    for (size_t k = 0; k < frames.size(); ++k) {
      t += kBenchFrameUs;
      const NavFrame& f = frames[k];
      const NavFrame& prev = frames[k == 0 ? 0 : k - 1];
      NavFrame dec;
      sample(st[kDec], ic, 4, [&] { keep(decimate(src[k].view(), DecimateMode::area, dec)); keep(dec); });
      Gate g;
      g.decide(frame_entropy_bits(prev));
      // As Perception::process: statistics and histogram in one pass, the entropy from it.
      FrameStats fs;
      FrameHistogram fh;
      sample(st[kGate], ic, 8, [&] {
        frame_stats_histogram(f, fs, fh);
        keep(fs);
        keep(g.decide(entropy_bits(fh)));
      });
      const FrameHistogram prev_h = frame_histogram(prev);
      const float prev_entropy = entropy_bits(prev_h);
      sample(st[kEnt], ic, 8, [&] { keep(measure_entropy(f, fs)); });
      sample(st[kSym], ic, 8, [&] { keep(measure_symmetry(f, fs)); });
      sample(st[kPha], ic, 8, [&] { keep(measure_phase(f, fs, hr)); });
      // The dissertation's literal form (not on the path): for the comparison only.
      sample(st[kPhs], ic, 8, [&] { keep(measure_phase_slice_sum(f, fs)); });
      sample(st[kVp], ic, 8, [&] { keep(measure_vanishing_point(f, fs, hr)); });
      sample(st[kLig], ic, 8, [&] { keep(measure_lights(f, fs, lp, hr)); });
      ew.push(f, t);
      sample(st[kTtc], ic, 4, [&] { keep(ew.measure(6.0f, 0.5f, 0.4f, 15.5f, ewp, hr)); });
      // The distance measures as the path computes them: from this frame's histogram (made
      // once, in the row above) and the previous processed frame's histogram and entropy.
      sample(st[kEd], ic, 8, [&] { keep(entropy_difference(prev_entropy, entropy_bits(fh))); });
      sample(st[kJef], ic, 8, [&] { keep(jeffrey_divergence(prev_h, fh)); });

      // The full frame on the same frame (state carried from frame to frame, like the robot).
      PerceptionOutput po{};
      CorridorGeometry geo{};
      sample(full, ic, 1, [&] {
        po = per_full.process(f, t, 0.4f);
        geo = compute_geometry(f, po, floor, gp);
        keep(geo);
      });
      Observations z{};
      for (size_t i = 0; i < z.size(); ++i) z[i] = Observation{i < 5 ? po.col_heading_deg[i < 5 ? i : 0] : po.dist_raw[i - 5], 1.0f, i < 5 ? po.col_used[i] : po.dist_valid[i - 5]};
      sample(st[kKf], ic, 1, [&] { keep(kf.step(1.0f / 30.0f, z, false)); });
      if (kf.distance_m() < 2.0f) kf.reset();
      sample(st[kGeo], ic, 4, [&] { keep(compute_geometry(f, po, floor, gp)); });
      // Gated: the frame once to set the reference, then again (skipped by the gate).
      (void)per_gated.process(f, t, 0.4f);
      per_gated.reset();
      (void)per_gated.process(f, t, 0.4f);
      bool was_gated = false;
      sample(gated, ic, 1, [&] {
        const PerceptionOutput& o = per_gated.process(f, t + 16000, 0.4f);
        was_gated = o.gated;
        keep(o);
      });
      if (!was_gated) {  // an uninformative frame (black, uniform) is never gated: not a sample
        ++gated_misses;
        gated.us.pop_back();
        if (!gated.insn.empty()) gated.insn.pop_back();
      }
      explore::Input in;
      in.t_us = t;
      in.percept = explorer_percept(make_perception_sample(po, geo), true);
      in.odom.v_mps = 0.4f;
      in.odom.x_m = 0.4 * static_cast<double>(t) * 1e-6;
      sample(st[kExp], ic, 1, [&] { keep(ex.step(in)); });
      if (ex.state() != explore::State::follow && ex.state() != explore::State::startup) ex.reset(t);
      sample(st[kSch], ic, 1, [&] { sch.tick(t, stime); });
    }
  }
  if (gated_misses > 0)
    std::fprintf(stderr, "lrnav bench: %d uninformative frames are not in the gated figures\n", gated_misses);

  const double full_us = percentile(full.us, 0.5), full_p99 = percentile(full.us, 0.99);
  const double gated_us = percentile(gated.us, 0.5), gated_p99 = percentile(gated.us, 0.99);
  const double dec_us = percentile(st[kDec].us, 0.5);
  const double per_frame_us = full_us + dec_us + percentile(st[kExp].us, 0.5) + percentile(st[kSch].us, 0.5);
  const double fps = 1e6 / per_frame_us;
  const double cpu30 = 100.0 * 30.0 * per_frame_us * 1e-6;
  const auto med_insn = [&](const Stage& s) { return ic.ok() ? percentile(s.insn, 0.5) : NAN; };

  if (a.has("--json")) {
    std::FILE* o = stdout;
    std::fprintf(o, "{\"frames\": %zu, \"passes\": %ld, \"source\": \"%s\", \"full_us\": ", frames.size(), passes,
                 dir.empty() ? "synthetic" : "dir");
    json_num(o, full_us);
    std::fputs(", \"full_p99_us\": ", o); json_num(o, full_p99);
    std::fputs(", \"gated_us\": ", o); json_num(o, gated_us);
    std::fputs(", \"gated_p99_us\": ", o); json_num(o, gated_p99);
    std::fputs(", \"full_insn\": ", o); json_num(o, med_insn(full));
    std::fputs(", \"gated_insn\": ", o); json_num(o, med_insn(gated));
    std::fputs(", \"stages\": {", o);
    for (size_t i = 0; i < st.size(); ++i) {
      std::fprintf(o, "%s\"%s\": ", i ? ", " : "", st[i].key);
      json_num(o, percentile(st[i].us, 0.5));
    }
    std::fputs("}, \"stages_p99_us\": {", o);
    for (size_t i = 0; i < st.size(); ++i) {
      std::fprintf(o, "%s\"%s\": ", i ? ", " : "", st[i].key);
      json_num(o, percentile(st[i].us, 0.99));
    }
    std::fputs("}, \"stages_insn\": {", o);
    for (size_t i = 0; i < st.size(); ++i) {
      std::fprintf(o, "%s\"%s\": ", i ? ", " : "", st[i].key);
      json_num(o, med_insn(st[i]));
    }
    std::fputs("}, \"fps\": ", o); json_num(o, fps);
    std::fputs(", \"cpu_percent_at_30hz\": ", o); json_num(o, cpu30);
    std::fputs("}\n", o);
    return 0;
  }

  std::printf("lrnav bench: %zu frames x %ld passes from %s\n", frames.size(), passes, what.c_str());
  std::printf("instructions: %s%s%s\n\n", ic.ok() ? "CPU counter (perf_event_open, user space)" : "n/a (",
              ic.ok() ? "" : ic.why(), ic.ok() ? "" : "; see tests/budget for callgrind counts)");
  std::printf("%-44s %9s %9s %9s | %-34s %8s %9s\n", "stage", "median us", "p99 us", "insn", "Table 8.1 (2011)", "ms",
              "speed-up");
  const auto line = [&](const Stage& s) {
    const double med = percentile(s.us, 0.5), p99 = percentile(s.us, 0.99), ins = med_insn(s);
    char insn[24] = "n/a";
    if (std::isfinite(ins)) std::snprintf(insn, sizeof insn, "%.0f", ins);
    std::printf("%-44s %9.3f %9.3f %9s | %-34s", s.label, med, p99, insn, s.paper);
    if (s.paper_ms > 0) std::printf(" %8.2f %8.0fx\n", s.paper_ms, s.paper_ms * 1000.0 / med);
    else std::printf(" %8s %9s\n", "-", "-");
  };
  for (const Stage& s : st) line(s);
  std::puts("");
  line(full);
  line(gated);
  Stage tot{"", "Full frame + downsampling", "Total (incl. capture, downsampling)", 3.65, {}, {}};
  tot.us.push_back(full_us + dec_us);
  std::printf("%-44s %9.3f %9s %9s | %-34s %8.2f %8.0fx\n", tot.label, full_us + dec_us, "", "", tot.paper, 3.65,
              3650.0 / (full_us + dec_us));
  std::printf("%-44s %9.3f %9s %9s | %-34s %8.2f %8.0fx\n", "Gated frame + downsampling", gated_us + dec_us, "", "",
              "Rapid perception frame", 0.28, 280.0 / (gated_us + dec_us));
  std::printf("\nper frame (downsampling + full frame + explorer + scheduler): %.2f us -> %.0f frames/s on one core, "
              "%.3f %% of a core at 30 Hz (2011: ~1000 frames/s, 3 %%)\n",
              per_frame_us, fps, cpu30);
  return 0;
}

}  // namespace lrnav::fw
