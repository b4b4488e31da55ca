// SPDX-License-Identifier: MIT
// lrnav sim: the whole controller (scheduler, perception, filter, explorer) in closed loop
// with the simulated camera and base (issue #4 item 6).
//
//   lrnav sim [--world FILE] [--minutes M] [--seed N] [--log FILE] [--json] [--realtime]
//
// --log writes one CSV row per control tick:
//   t_s,x_m,z_m,yaw_deg,v_mps,w_dps,state,heading_deg,distance_m,collision,
//   heading_valid,distance_valid,clearance_m,coverage,cmd_v_mps,cmd_w_dps,faults,reason,
//   obstacle_clearance_m,min_obstacle_clearance_m,obstacle_collision,safety_action,
//   safety_reason,safety_free_m,protective_stops,safety_interventions,path_blocked,
//   vision_kl_bits,vision_obstacle,odo_heading_deg
// x_m, z_m, yaw_deg are the TRUE pose in world coordinates (docs/worlds.md: +x right of the
// start heading, +z the start heading, yaw positive turning right); v_mps, w_dps the true
// velocities (w positive turning right, like yaw); heading_deg, distance_m what perception
// reported (filtered; empty when not valid); collision 1 while the footprint touches a wall;
// cmd_w_dps the command sent to the base, also positive turning right. Issue #10 columns:
// obstacle_clearance_m / min_obstacle_clearance_m the TRUE distance from the footprint to the
// nearest box or person now / so far (empty in worlds without any), obstacle_collision 1
// while touching one; safety_action (pass, slow, stop, hold), safety_reason and
// safety_free_m the protective layer's verdict on this tick's command, protective_stops and
// safety_interventions its counters so far, path_blocked 1 while a stop has lasted
// safety.blocked_after_s; vision_kl_bits and vision_obstacle the vision cue on the latest frame;
// odo_heading_deg the explorer's odometric heading against the nearest axis of its snapped
// frame (degrees, positive turned right, like heading_deg): what it steers on when it rejects
// the perceived heading.
// --frames DIR records every frame the controller received as DIR/frame_NNNNNN.pgm with
// DIR/truth.csv (frame,t_s,x_m,z_m,yaw_deg: the true camera pose), a replayable folder.
// Progress goes to stderr once per simulated minute; the summary to stdout at the end (one
// JSON object with --json). Exit status 0, or 1 with --check when a target was missed
// (a collision with a wall, a box or a person, clearance below 0.15 m or coverage below 80 %),
// 2 on bad input.
//
// --serve-p3at tcp:HOST:PORT (issue 6 item 6): no explorer; the simulated Pioneer controller
// on that address drives the simulated base in real time for an external client
// (firmware/sim_serve.h, docs/simulation.md).
#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>

#include "drivers/sim/world_toml.h"
#include "firmware/args.h"
#include "firmware/config.h"
#include "firmware/run_setup.h"
#include "firmware/commands.h"
#include "firmware/sim_serve.h"
#include "firmware/sim_session.h"
#include "firmware/thread_cpu_clock.h"

namespace lrnav::fw {
namespace {

constexpr double kPi = 3.14159265358979323846;

class HostClock final : public hal::Clock {
 public:
  int64_t now_us() const override {
    return std::chrono::duration_cast<std::chrono::microseconds>(
               std::chrono::steady_clock::now().time_since_epoch()).count();
  }
  void sleep_until_us(int64_t t_us) override {
    std::this_thread::sleep_until(std::chrono::steady_clock::time_point(std::chrono::microseconds(t_us)));
  }
};

class StderrLog final : public hal::Log {
 public:
  void write(hal::LogLevel level, const char* component, const char* message) override {
    if (static_cast<int>(level) > static_cast<int>(threshold)) return;
    std::fprintf(stderr, "<%d>%s: %s\n", static_cast<int>(level), component, message);
  }
};

// A log file that is closed on every path.
struct File {
  std::FILE* f = nullptr;
  File() = default;
  File(const File&) = delete;
  File& operator=(const File&) = delete;
  ~File() {
    if (f) std::fclose(f);
  }
};

void write_log_row(std::FILE* f, const SimSession& s) {
  const sim::Pose& p = s.base().truth();
  const Telemetry& t = s.controller().telemetry();
  const PerceptionSample& ps = t.perception;
  std::fprintf(f, "%.4f,%.4f,%.4f,%.3f,%.4f,%.3f,%s,", s.sim_seconds(), p.x_m, p.z_m, p.yaw_deg,
               s.base().true_v_mps(), s.base().true_w_dps(), explore::state_name(t.state));
  if (ps.heading_valid) std::fprintf(f, "%.3f", static_cast<double>(ps.heading_deg));
  std::fputc(',', f);
  if (ps.distance_valid) std::fprintf(f, "%.3f", static_cast<double>(ps.distance_m));
  // reason: why the state changed in this tick (the last transition's reason), else empty.
  const char* reason = t.n_transitions > 0 ? explore::reason_name(t.transitions[t.n_transitions - 1].reason) : "";
  std::fprintf(f, ",%d,%d,%d,%.4f,%.4f,%.4f,%.3f,%u,%s", s.base().in_contact() ? 1 : 0, ps.heading_valid ? 1 : 0,
               ps.distance_valid ? 1 : 0, s.scorer().last_clearance_m(), s.scorer().coverage(),
               static_cast<double>(t.cmd.v_mps), -static_cast<double>(t.cmd.w_radps) * 180.0 / kPi,
               static_cast<unsigned>(t.faults), reason);
  std::fputc(',', f);
  if (!s.world().obstacles.empty() || !s.world().people.empty())
    std::fprintf(f, "%.4f,%.4f", s.base().obstacle_clearance_m(), s.base().min_obstacle_clearance_m());
  else
    std::fputc(',', f);
  const double th = s.controller().explorer().pose_theta();
  const double axis = std::round(th / (0.5 * kPi)) * (0.5 * kPi);
  std::fprintf(f, ",%d,%s,%s,%.3f,%u,%u,%d,%.3f,%d,%.3f\n", s.base().in_obstacle_contact() ? 1 : 0,
               safety_action_name(t.safety.action), t.safety.action == SafetyAction::pass ? "" : safety_reason_name(t.safety.reason),
               static_cast<double>(t.safety.free_m), t.protective_stops, t.interventions, t.path_blocked ? 1 : 0,
               static_cast<double>(t.cue.kl_bits), t.cue.detected ? 1 : 0, explore::wrap_pi(axis - th) * 180.0 / kPi);
}

bool record_frame(const std::string& dir, uint32_t index, const SimSession& s, std::FILE* truth) {
  const hal::CapturedFrame& f = s.camera().last_frame();
  const sim::Pose& p = s.camera().last_camera_pose();
  char name[32];
  std::snprintf(name, sizeof name, "/frame_%06u.pgm", index);
  File out;
  out.f = std::fopen((dir + name).c_str(), "wb");
  if (!out.f) return false;
  std::fprintf(out.f, "P5\n%d %d\n255\n", NavFrame::kWidth, NavFrame::kHeight);
  if (std::fwrite(f.frame.px.data(), 1, f.frame.px.size(), out.f) != f.frame.px.size()) return false;
  const double t_s = static_cast<double>(f.t_us - s.start_us()) * 1e-6;
  return std::fprintf(truth, "%u,%.4f,%.4f,%.4f,%.3f\n", index, t_s, p.x_m, p.z_m, p.yaw_deg) > 0;
}

// JSON string body: the world name is the only free text.
std::string json_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", static_cast<unsigned>(c));
      o += b;
    } else {
      o += c;
    }
  }
  return o;
}

void print_json(const SimSession& s, const SimSummary& m, uint64_t seed, double wall_s) {
  char min_obs[32] = "null";
  if (m.min_obstacle_clearance_m >= 0.0) std::snprintf(min_obs, sizeof min_obs, "%.4f", m.min_obstacle_clearance_m);
  const sched::Scheduler& sc = s.controller().scheduler();
  const sched::TickStats& ts = sc.tick_stats();
  std::printf("{\"world\":\"%s\",\"seed\":%" PRIu64 ",\"sim_minutes\":%.4f,\"wall_s\":%.3f,\"distance_m\":%.3f,"
              "\"collisions\":%u,\"min_clearance_m\":%.4f,\"coverage\":%.4f,\"corridors_visited\":%d,"
              "\"corridors\":%d,\"turns\":%u,\"dead_ends\":%u,\"ends\":%u,\"recoveries\":%u,\"scans\":%u,"
              "\"transitions\":%u,\"frames\":%u,\"obstacle_collisions\":%u,\"protective_stops\":%u,"
              "\"safety_interventions\":%u,\"path_blocked\":%u,\"wall_guards\":%u,\"min_obstacle_clearance_m\":%s,",
              json_escape(s.world().name).c_str(), seed, m.sim_s / 60.0, wall_s, m.distance_m, m.collisions,
              m.min_clearance_m, m.coverage, m.corridors_visited, m.corridors, m.turns, m.dead_ends, m.ends,
              m.recoveries, m.scans, m.transitions, m.frames, m.obstacle_collisions, m.protective_stops,
              m.safety_interventions, m.blocked, m.wall_guards, min_obs);
  std::printf("\"cpu\":{\"tick_budget_us\":%u,\"ticks\":%u,\"tick_mean_us\":%.2f,\"tick_max_us\":%u,"
              "\"tick_overruns\":%u,\"tasks\":[",
              sc.tick_budget_us(), ts.ticks, static_cast<double>(ts.mean_us()), ts.max_us, ts.overruns);
  for (int i = 0; i < sc.size(); ++i) {
    const sched::TaskSpec& t = sc.task(i);
    const sched::TaskStats& st = sc.stats(i);
    std::printf("%s{\"name\":\"%s\",\"rate_hz\":%.2f,\"budget_us\":%u,\"count\":%u,\"min_us\":%u,"
                "\"mean_us\":%.2f,\"max_us\":%u,\"overruns\":%u,\"slips\":%u,\"skips\":%u}",
                i ? "," : "", t.name, static_cast<double>(t.rate_hz), t.budget_us, st.count, st.min_us,
                static_cast<double>(st.mean_us()), st.max_us, st.overruns, st.slips, st.skips);
  }
  std::printf("]}}\n");
}

void print_text(const SimSession& s, const SimSummary& m, uint64_t seed, double wall_s) {
  std::printf("lrnav sim: world %s, seed %" PRIu64 ", %.2f simulated minutes in %.1f s\n", s.world().name.c_str(),
              seed, m.sim_s / 60.0, wall_s);
  std::printf("  distance      %.1f m\n  collisions    %u\n  min clearance %.3f m\n  coverage      %.1f %%\n",
              m.distance_m, m.collisions, m.min_clearance_m, 100.0 * m.coverage);
  std::printf("  obstacles     %u collisions, min clearance %s\n  safety layer  %u protective stops, %u interventions, %u blocked\n"
              "  wall guard    %u stops of the explorer's own (sonars, before the layer)\n",
              m.obstacle_collisions,
              m.min_obstacle_clearance_m >= 0.0 ? (std::to_string(m.min_obstacle_clearance_m).substr(0, 5) + " m").c_str() : "-",
              m.protective_stops, m.safety_interventions, m.blocked, m.wall_guards);
  std::printf("  corridors     %d of %d visited\n  ends %u, turns %u, dead ends %u, recoveries %u, scans %u\n",
              m.corridors_visited, m.corridors, m.ends, m.turns, m.dead_ends, m.recoveries, m.scans);
  const sched::Scheduler& sc = s.controller().scheduler();
  const sched::TickStats& ts = sc.tick_stats();
  std::printf("  cpu per tick  mean %.1f us, max %u us, budget %u us, %u overruns in %u ticks\n",
              static_cast<double>(ts.mean_us()), ts.max_us, sc.tick_budget_us(), ts.overruns, ts.ticks);
  std::printf("  %-12s %8s %8s %9s %8s %8s %6s %6s %6s\n", "task", "rate_hz", "count", "mean_us", "max_us",
              "budget", "over", "slips", "skips");
  for (int i = 0; i < sc.size(); ++i) {
    const sched::TaskSpec& t = sc.task(i);
    const sched::TaskStats& st = sc.stats(i);
    std::printf("  %-12s %8.1f %8u %9.1f %8u %8u %6u %6u %6u\n", t.name, static_cast<double>(t.rate_hz), st.count,
                static_cast<double>(st.mean_us()), st.max_us, t.budget_us, st.overruns, st.slips, st.skips);
  }
}

}  // namespace

int cmd_sim(int argc, char** argv) {
  Args a("sim", "[options]");
  a.option("--world", "FILE", "world file (TOML, docs/worlds.md); default: the built-in floor plan");
  a.option("--minutes", "M", "simulated minutes, fractions allowed", "5");
  a.option("--seed", "N", "seed of the sensor noise and odometry drift", "1");
  a.option("--log", "FILE", "CSV, one row per control tick (true pose, state, perception)");
  a.option("--frames", "DIR", "record the frames and their true camera pose (truth.csv) into DIR");
  a.option("--config", "FILE",
           "configuration (lrnav.toml): its [explorer], [safety] and base speed limits (rates, camera and "
           "calibration stay the simulator's); default: the built-in defaults");
  a.flag("--json", "print the summary as one JSON object");
  a.flag("--realtime", "pace the simulation to the wall clock (default: as fast as possible)");
  a.flag("--check", "exit 1 unless no collision (walls, boxes, people), clearance >= 0.15 m and coverage >= 80 %");
  a.flag("--verbose", "log the controller's transitions to stderr");
  a.flag("--quiet", "no progress on stderr");
  a.option("--serve-p3at", "tcp:HOST:PORT",
           "no explorer: serve the simulated robot's Pioneer controller there (real time; PORT 0 = any free port)");
  if (!a.parse(argc, argv)) return a.help_requested() ? 0 : 2;
  if (!a.positional().empty()) {
    std::fprintf(stderr, "lrnav sim: unexpected argument '%s'\n", a.positional()[0].c_str());
    return 2;
  }
  double minutes = 0.0;
  long seed = 0;
  if (!a.get_double("--minutes", 1e-3, 7 * 24 * 60.0, minutes) || !a.get_int("--seed", 0, 0x7fffffffL, seed)) return 2;

  sim::World world = sim::default_world();
  if (a.has("--world")) {
    std::string err;
    if (Status s = sim::load_world_file(a.value("--world"), world, err); !s) {
      std::fprintf(stderr, "lrnav sim: %s\n", err.c_str());
      return 2;
    }
  }
  File log_file;
  if (a.has("--log")) {
    log_file.f = std::fopen(a.value("--log"), "w");
    if (!log_file.f) {
      std::fprintf(stderr, "lrnav sim: cannot write the log '%s'\n", a.value("--log"));
      return 2;
    }
    std::fprintf(log_file.f, "t_s,x_m,z_m,yaw_deg,v_mps,w_dps,state,heading_deg,distance_m,collision,"
                             "heading_valid,distance_valid,clearance_m,coverage,cmd_v_mps,cmd_w_dps,faults,reason,"
                             "obstacle_clearance_m,min_obstacle_clearance_m,obstacle_collision,safety_action,safety_reason,"
                             "safety_free_m,protective_stops,safety_interventions,path_blocked,vision_kl_bits,vision_obstacle,"
                             "odo_heading_deg\n");
  }
  if (a.has("--serve-p3at")) return cmd_sim_serve(a, world, minutes, static_cast<uint64_t>(seed), log_file.f);
  File truth_file;
  std::string frames_dir;
  if (a.has("--frames")) {
    frames_dir = a.value("--frames");
    std::error_code ec;
    std::filesystem::create_directories(frames_dir, ec);
    truth_file.f = std::fopen((frames_dir + "/truth.csv").c_str(), "w");
    if (ec || !truth_file.f) {
      std::fprintf(stderr, "lrnav sim: cannot record frames into '%s'\n", frames_dir.c_str());
      return 2;
    }
    std::fprintf(truth_file.f, "frame,t_s,x_m,z_m,yaw_deg\n");
  }
  std::unique_ptr<PerceptionStage> perception;
  if (Status s = make_core_perception(perception); !s) {
    std::fprintf(stderr, "lrnav sim: the perception pipeline (core/perception.h) is not in this build: %s\n",
                 errc_name(s.code));
    return 2;
  }

  HostClock host;       // wall time: --realtime pacing and wall_s
  ThreadCpuClock work;  // the scheduler's work clock: CPU time of this thread
  StderrLog log;
  log.threshold = a.has("--verbose") ? hal::LogLevel::info : hal::LogLevel::warning;
  SimSessionOptions opt;
  opt.seed = static_cast<uint64_t>(seed);
  if (a.has("--config")) {
    const std::string path = a.value("--config");
    Config cfg;
    std::vector<ConfigError> errors;
    if (!load_config_file(path, cfg, errors)) {
      for (const ConfigError& e : errors) std::fprintf(stderr, "lrnav sim: %s\n", format_error(path, e).c_str());
      return 2;
    }
    RunSetup setup;
    std::string err;
    if (!make_run_setup(cfg, path, setup, err)) {
      std::fprintf(stderr, "lrnav sim: %s: %s\n", path.c_str(), err.c_str());
      return 2;
    }
    // The robot's behaviour from the file; rates, budgets and timeouts stay the simulator's
    // (lrnav run polls a serial base at four times the tick rate; the simulated base is read
    // once a tick, as the closed-loop tests run it).
    ControllerConfig& c = opt.controller;
    c.explorer = setup.controller.explorer;
    c.safety = setup.controller.safety;
    c.vision_cue = setup.controller.vision_cue;
    c.cue = setup.controller.cue;
    c.cue_learn_margin_m = setup.controller.cue_learn_margin_m;
  }
  SimSession session(world, opt, work, log);
  if (Status s = session.start(std::move(perception)); !s) {
    std::fprintf(stderr, "lrnav sim: the controller did not start: %s\n", errc_name(s.code));
    return 2;
  }
  const bool quiet = a.has("--quiet");
  const bool realtime = a.has("--realtime");
  const double total_s = minutes * 60.0;
  const int64_t wall0 = host.now_us();
  double next_progress_s = 60.0;
  uint32_t recorded = 0;
  if (!quiet) std::fprintf(stderr, "lrnav sim: world %s, %.2f simulated minutes, seed %ld\n", world.name.c_str(), minutes, seed);
  while (session.sim_seconds() < total_s) {
    session.step();
    if (log_file.f) write_log_row(log_file.f, session);
    if (truth_file.f && session.camera().status().frames != recorded) {
      recorded = session.camera().status().frames;
      if (!record_frame(frames_dir, recorded - 1, session, truth_file.f)) {
        std::fprintf(stderr, "lrnav sim: writing frames into '%s' failed\n", frames_dir.c_str());
        return 2;
      }
    }
    if (realtime) host.sleep_until_us(wall0 + static_cast<int64_t>(session.sim_seconds() * 1e6));
    if (!quiet && session.sim_seconds() >= next_progress_s) {
      const SimSummary m = session.summary();
      std::fprintf(stderr, "  %6.1f/%.1f min  %7.1f m  coverage %5.1f %%  corridors %d/%d  collisions %u  %s\n",
                   m.sim_s / 60.0, minutes, m.distance_m, 100.0 * m.coverage, m.corridors_visited, m.corridors,
                   m.collisions, explore::state_name(session.controller().telemetry().state));
      next_progress_s += 60.0;
    }
  }
  session.stop();
  const double wall_s = static_cast<double>(host.now_us() - wall0) * 1e-6;
  const SimSummary m = session.summary();
  if (a.has("--json")) {
    print_json(session, m, static_cast<uint64_t>(seed), wall_s);
  } else {
    print_text(session, m, static_cast<uint64_t>(seed), wall_s);
  }
  if (log_file.f && std::fflush(log_file.f) != 0) {
    std::fprintf(stderr, "lrnav sim: writing the log failed\n");
    return 2;
  }
  if (a.has("--check")) {
    const bool ok = m.collisions == 0 && m.obstacle_collisions == 0 && m.min_clearance_m >= 0.15 && m.coverage >= 0.80;
    if (!ok) std::fprintf(stderr, "lrnav sim: targets missed (collisions 0, clearance >= 0.15 m, coverage >= 80 %%)\n");
    return ok ? 0 : 1;
  }
  return 0;
}

}  // namespace lrnav::fw
