// SPDX-License-Identifier: MIT
// The lrnav configuration file (TOML, read with toml++ in its no-exceptions mode). Every key
// is declared once in a schema (config.cpp) with its type, range and default; an unknown
// key, a wrong type or a value out of range is an error naming the key and its line, and a
// configuration with any error is never used (nothing moves). docs/configuration.md
// documents each key.
#pragma once

#include <string>
#include <vector>

namespace lrnav::fw {

struct CameraConfig {
  std::string device = "/dev/video0";  // V4L2 device, or replay:DIR (frames of a folder, paced at fps)
  std::vector<std::string> formats = {"GREY", "YUYV", "MJPG"};  // preference order
  int width = 160;         // requested capture size; the driver picks the nearest offered
  int height = 120;
  int fps = 30;
  double hfov_deg = 56.0;  // horizontal field of view of the lens
  int stall_timeout_ms = 200;
};

struct P3atOptions {
  double distance_unit_mm = 1.0;     // 1.0 current firmware, 0.465 older
  int host_baud = 0;                 // 0 = stay at the port's rate
  bool request_config = false;
  double diff_conv_factor = 0.0034;  // p3at.p DiffConvFactor
  int max_accel_mmps2 = 300;         // SETA at connect; 0 = leave the controller's value
};

struct CanOptions {
  int left_node = 1;
  int right_node = 2;
  int heartbeat_timeout_ms = 300;   // consumer timeout for each drive's heartbeat
  int heartbeat_period_ms = 100;    // producer time written to each drive (0x1017)
  int sdo_timeout_ms = 100;
  double wheel_radius_m = 0.1075;   // P3AT: 215 mm wheels
  double track_m = 0.4;             // effective wheel separation
  double counts_per_rev = 40000.0;  // drive velocity units (0x60FF/0x606C) per wheel revolution
  bool left_inverted = true;        // left motor mounted mirrored: positive = backwards
  bool right_inverted = false;
};

struct BaseConfig {
  std::string port = "serial:/dev/ttyS0@9600";  // serial:DEVICE[@BAUD], tcp:HOST:PORT, can:IFACE
  double max_speed_mps = 0.5;
  double max_turn_dps = 60.0;
  int link_timeout_ms = 150;        // silence -> zero velocity, state lost
  int reconnect_after_ms = 1000;    // silence -> reconnect
  int connect_timeout_ms = 5000;
  P3atOptions p3at;
  CanOptions can;
};

struct SafetyConfig {
  double stop_distance_m = 0.35;        // protective stop distance from the footprint
  int perception_timeout_ms = 500;      // no valid perception for this long -> stop
  double slow_distance_m = 1.20;        // speed limit below this free distance
  double turn_margin_m = 0.05;          // clearance needed to rotate in place
  int sonar_stale_ms = 800;             // a transducer silent this long = an obstacle on its side
  int ring_stale_ms = 150;              // no sonar reading at all this long = stop
  int clear_hold_ms = 1000;             // after a stop, resume once clear this long
  int sonar_memory_ms = 1000;           // readings this recent (placed by odometry) may clear an echo's arc
  double blocked_after_s = 8.0;         // a stop this long tells the explorer the path is blocked
  bool vision_cue = true;               // the vision obstacle cue (core/obstacle_cue.h)
  double vision_kl_threshold_bits = 0.60;
  double vision_learn_margin_m = 0.20;  // the floor model learns while the sonars see this far past its region
};

struct PerceptionConfig {
  double gate_threshold = 0.01;   // rapid-perception gate: entropy change / first-frame entropy
  std::string calibration_file;   // empty = the built-in 56-degree calibration
};

struct SchedulerConfig {
  int tick_hz = 30;
  int budget_camera_us = 2000;
  int budget_perception_us = 5000;
  int budget_filter_us = 500;
  int budget_explorer_us = 500;
  int budget_base_us = 1000;
  int budget_log_us = 1000;
};

struct LogConfig {
  std::string flight_recorder = "/var/lib/lrnav/flight.bin";  // empty = no flight recorder
  int flight_recorder_slots = 16384;  // 64-byte records: 1 MiB, about nine minutes at 30 Hz
  int status_interval_s = 5;          // STATUS= line, status log line and task statistics
};

// The explorer's memory of places (core/branch_memory.h, ExplorerConfig in core/explorer.h).
struct ExplorerTuning {
  bool branch_memory = true;            // end stops: probe the exit taken least first
  double branch_match_radius_m = 2.0;   // an end stop this close to a remembered one is that place
  double side_memory_radius_m = 1.5;    // no side probe this close to one that found walls both sides
  double sonar_guard_m = 0.5;           // sonars see the path closed this near: the explorer stops itself (0 = off)
  double sonar_guard_axis_deg = 12.0;   // ... aligned within this: the corridor's end; otherwise recover
  double keep_right_wall_m = 1.0;       // wide corridors: keep the right wall this far from the centre (0 = centre line)
  double keep_right_min_width_m = 2.7;  // ... in corridors measured at least this wide
};

struct Config {
  std::string log_level = "info";  // error, warning, notice, info, debug
  LogConfig log;
  CameraConfig camera;
  BaseConfig base;
  SafetyConfig safety;
  PerceptionConfig perception;
  SchedulerConfig scheduler;
  ExplorerTuning explorer;
};

struct ConfigError {
  std::string key;   // dotted path, empty for a syntax error
  int line = 0;      // 1-based, 0 when unknown
  std::string message;
};

// Parses and validates; returns false with every error found (in file order).
bool load_config_file(const std::string& path, Config& out, std::vector<ConfigError>& errors);
bool load_config_string(const std::string& text, const std::string& source_name, Config& out,
                        std::vector<ConfigError>& errors);
// "FILE:LINE: key: message"
std::string format_error(const std::string& source, const ConfigError& e);
// A path from the configuration: relative paths are taken from the folder of the file.
std::string resolve_config_path(const std::string& config_file, const std::string& path);

// Every key with its effective value, one "key = value" line each, in schema order.
std::string dump_effective(const Config& c);

}  // namespace lrnav::fw
