// SPDX-License-Identifier: MIT
#include "firmware/run_setup.h"

#include <algorithm>

#include "drivers/file/image_file.h"
#include "drivers/v4l2/fourcc.h"

namespace lrnav::fw {

bool make_run_setup(const Config& cfg, const std::string& config_path, RunSetup& out, std::string& err) {
  RunSetup s;
  // Camera.
  s.camera_fps = cfg.camera.fps;
  if (cfg.camera.device.compare(0, 7, "replay:") == 0) {
    s.camera = CameraKind::replay;
    s.replay_dir = resolve_config_path(config_path, cfg.camera.device.substr(7));
  } else {
    s.camera = CameraKind::v4l2;
    if (!s.v4l2.set_device(cfg.camera.device.c_str())) {
      err = "camera.device: '" + cfg.camera.device + "' is too long for a device path";
      return false;
    }
    s.v4l2.request.n_formats = 0;
    for (const std::string& f : cfg.camera.formats) {
      uint32_t code = 0;
      if (!v4l2::parse_fourcc(f.c_str(), code) || s.v4l2.request.n_formats >= v4l2::kMaxPreferences) {
        err = "camera.formats: '" + f + "' cannot be requested";
        return false;
      }
      s.v4l2.request.formats[static_cast<size_t>(s.v4l2.request.n_formats++)] = code;
    }
    s.v4l2.request.width = static_cast<uint32_t>(cfg.camera.width);
    s.v4l2.request.height = static_cast<uint32_t>(cfg.camera.height);
    s.v4l2.request.fps = cfg.camera.fps;
    s.v4l2.stall_timeout_ms = cfg.camera.stall_timeout_ms;
  }

  // Perception.
  s.perception.hfov_deg = static_cast<float>(cfg.camera.hfov_deg);
  s.perception.gate_enabled = cfg.perception.gate_threshold > 0.0;
  s.perception.gate_fraction = static_cast<float>(cfg.perception.gate_threshold);
  if (!cfg.perception.calibration_file.empty()) {
    // Read here rather than with replay_session.h's load_calibration: that header's
    // PerceptionConfig is core's, and this file sees firmware/config.h's of the same name.
    const std::string path = resolve_config_path(config_path, cfg.perception.calibration_file);
    std::string text, why;
    if (!drv::read_text_file(path, text, why).ok()) {
      err = "perception.calibration_file: " + why;
      return false;
    }
    CalibrationError ce;
    if (!parse_calibration(text.data(), text.size(), s.calibration, ce).ok()) {
      err = "perception.calibration_file: " + path + ":" + std::to_string(ce.line) + ": " + ce.what;
      return false;
    }
  }

  // Controller: every task at the tick rate; camera, perception and filter are one task.
  ControllerConfig& c = s.controller;
  const SchedulerConfig& sc = cfg.scheduler;
  c.frame_rate_hz = static_cast<float>(sc.tick_hz);
  // Base I/O at four times the tick rate: a silent link is noticed within link_timeout_ms
  // plus a quarter tick (150 + 8 ms at 30 Hz), inside the 200 ms of issue 6 with room for
  // scheduling latency. A base update is a non-blocking read: the extra wake-ups are cheap.
  c.base_rate_hz = static_cast<float>(std::min(4 * sc.tick_hz, 240));
  c.stats_period_s = static_cast<float>(cfg.log.status_interval_s);
  c.tick_budget_us = static_cast<uint32_t>(1000000 / sc.tick_hz);
  c.camera_budget_us = static_cast<uint32_t>(sc.budget_camera_us + sc.budget_perception_us + sc.budget_filter_us);
  c.explorer_budget_us = static_cast<uint32_t>(sc.budget_explorer_us);
  c.base_budget_us = static_cast<uint32_t>(sc.budget_base_us);
  c.stats_budget_us = static_cast<uint32_t>(sc.budget_log_us);
  c.camera_wait_ms = 0;  // the capture thread waits, not the loop (firmware/threaded_camera.h)
  c.perception_timeout_us = int64_t{cfg.safety.perception_timeout_ms} * 1000;
  c.camera_stall_us = int64_t{cfg.camera.stall_timeout_ms} * 1000;
  c.base_timeout_us = int64_t{cfg.base.link_timeout_ms} * 1000;
  c.invalid_turn_dps = std::min(c.invalid_turn_dps, static_cast<float>(cfg.base.max_turn_dps));
  c.explorer.max_speed_mps = static_cast<float>(cfg.base.max_speed_mps);
  c.explorer.max_turn_dps = static_cast<float>(cfg.base.max_turn_dps);
  c.explorer.approach_speed_mps = std::min(c.explorer.approach_speed_mps, c.explorer.max_speed_mps);
  c.explorer.branch_memory = cfg.explorer.branch_memory;
  c.explorer.branch_match_radius_m = static_cast<float>(cfg.explorer.branch_match_radius_m);
  c.explorer.side_memory_radius_m = static_cast<float>(cfg.explorer.side_memory_radius_m);
  c.explorer.sonar_guard_m = static_cast<float>(cfg.explorer.sonar_guard_m);
  c.explorer.sonar_guard_axis_deg = static_cast<float>(cfg.explorer.sonar_guard_axis_deg);
  c.explorer.keep_right_wall_m = static_cast<float>(cfg.explorer.keep_right_wall_m);
  c.explorer.keep_right_min_width_m = static_cast<float>(cfg.explorer.keep_right_min_width_m);
  const fw::SafetyConfig& sf = cfg.safety;
  c.safety.stop_distance_m = static_cast<float>(sf.stop_distance_m);
  c.safety.slow_distance_m = static_cast<float>(sf.slow_distance_m);
  c.safety.lookahead_m = std::max(c.safety.lookahead_m, c.safety.slow_distance_m);
  c.safety.turn_margin_m = static_cast<float>(sf.turn_margin_m);
  c.safety.max_speed_mps = static_cast<float>(std::max(cfg.base.max_speed_mps, 0.05));
  c.safety.sonar_stale_us = int64_t{sf.sonar_stale_ms} * 1000;
  c.safety.ring_stale_us = int64_t{sf.ring_stale_ms} * 1000;
  c.safety.clear_hold_us = int64_t{sf.clear_hold_ms} * 1000;
  c.safety.sonar_memory_us = int64_t{sf.sonar_memory_ms} * 1000;
  c.safety.blocked_after_us = static_cast<int64_t>(sf.blocked_after_s * 1e6);
  c.vision_cue = sf.vision_cue;
  c.cue.kl_threshold_bits = static_cast<float>(sf.vision_kl_threshold_bits);
  c.cue_learn_margin_m = static_cast<float>(sf.vision_learn_margin_m);
  c.cue.hfov_deg = static_cast<float>(cfg.camera.hfov_deg);
  const char* why = nullptr;
  if (!validate(c, &why)) {
    err = std::string("the controller rejects this configuration (scheduler, safety, base limits): ") + why;
    return false;
  }
  s.flight_recorder = resolve_config_path(config_path, cfg.log.flight_recorder);
  out = std::move(s);
  return true;
}

}  // namespace lrnav::fw
