// SPDX-License-Identifier: MIT
// toml++ in its no-exceptions mode, header-only (the top-level CMakeLists.txt sets both on
// PkgConfig::TOMLPP: Debian's shared library is built with exceptions).
#ifndef TOML_EXCEPTIONS
#define TOML_EXCEPTIONS 0
#endif
#include "firmware/config.h"

#include <toml++/toml.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/toml_prescan.h"
#include "drivers/p3at/port_spec.h"

static_assert(!TOML_EXCEPTIONS, "the configuration reader uses toml++ without exceptions");

namespace lrnav::fw {

namespace {

enum class Kind { integer, real, boolean, string, string_list };

struct Val {
  int64_t i = 0;
  double d = 0.0;
  bool b = false;
  std::string s;
  std::vector<std::string> list;
};

using Setter = void (*)(Config&, const Val&);
using Getter = std::string (*)(const Config&);
using Checker = std::string (*)(const Val&);  // "" = fine, else the message

struct Key {
  const char* path;
  Kind kind;
  double lo, hi;
  Setter set;
  Getter get;
  Checker check;
};

std::string fmt_d(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.6g", v);
  std::string s = b;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // stays a TOML float
  return s;
}
std::string fmt_s(const std::string& v) {
  std::string o = "\"";
  for (char c : v) {
    if (c == '"' || c == '\\') o += '\\';
    o += c;
  }
  return o + "\"";
}
std::string fmt_list(const std::vector<std::string>& v) {
  std::string o = "[";
  for (size_t i = 0; i < v.size(); ++i) o += (i ? ", " : "") + fmt_s(v[i]);
  return o + "]";
}

std::string check_log_level(const Val& v) {
  for (const char* l : {"error", "warning", "notice", "info", "debug"})
    if (v.s == l) return "";
  return "'" + v.s + "' is not one of error, warning, notice, info, debug";
}
std::string check_port(const Val& v) {
  p3at::PortSpec p;
  char err[200];
  if (!p3at::parse_port_spec(v.s.c_str(), p, err, sizeof err)) return err;
  return "";
}
std::string check_formats(const Val& v) {
  if (v.list.empty()) return "the format list is empty (want some of GREY, YUYV, MJPG)";
  for (size_t i = 0; i < v.list.size(); ++i) {
    const std::string& f = v.list[i];
    if (f != "GREY" && f != "YUYV" && f != "MJPG") return "format '" + f + "' is not one of GREY, YUYV, MJPG";
    for (size_t j = 0; j < i; ++j)
      if (v.list[j] == f) return "format '" + f + "' is listed twice";
  }
  return "";
}
std::string check_device(const Val& v) {
  if (v.s.empty()) return "empty device path";
  if (v.s.compare(0, 7, "replay:") == 0 && v.s.size() == 7) return "replay: needs a folder of frames (replay:DIR)";
  return "";
}
std::string check_host_baud(const Val& v) {
  if (v.i == 0 || p3at::is_supported_baud(static_cast<int>(v.i))) return "";
  return std::to_string(v.i) + " is not 0 or one of 9600, 19200, 38400, 57600, 115200";
}

#define LR_REAL(P, M, LO, HI) \
  {P, Kind::real, LO, HI, [](Config& c, const Val& v) { c.M = v.d; }, [](const Config& c) { return fmt_d(c.M); }, nullptr}
#define LR_INT(P, M, LO, HI)                                                                           \
  {P, Kind::integer, LO, HI, [](Config& c, const Val& v) { c.M = static_cast<int>(v.i); },             \
   [](const Config& c) { return std::to_string(c.M); }, nullptr}
#define LR_INT_CHECK(P, M, LO, HI, CHECK)                                                              \
  {P, Kind::integer, LO, HI, [](Config& c, const Val& v) { c.M = static_cast<int>(v.i); },             \
   [](const Config& c) { return std::to_string(c.M); }, CHECK}
#define LR_BOOL(P, M) \
  {P, Kind::boolean, 0, 0, [](Config& c, const Val& v) { c.M = v.b; }, [](const Config& c) { return std::string(c.M ? "true" : "false"); }, nullptr}
#define LR_STR(P, M, CHECK) \
  {P, Kind::string, 0, 0, [](Config& c, const Val& v) { c.M = v.s; }, [](const Config& c) { return fmt_s(c.M); }, CHECK}
#define LR_LIST(P, M, CHECK) \
  {P, Kind::string_list, 0, 0, [](Config& c, const Val& v) { c.M = v.list; }, [](const Config& c) { return fmt_list(c.M); }, CHECK}

const Key kKeys[] = {
    LR_STR("log_level", log_level, check_log_level),
    LR_STR("log.flight_recorder", log.flight_recorder, nullptr),
    LR_INT("log.flight_recorder_slots", log.flight_recorder_slots, 64, 1048576),
    LR_INT("log.status_interval_s", log.status_interval_s, 1, 3600),
    LR_STR("camera.device", camera.device, check_device),
    LR_LIST("camera.formats", camera.formats, check_formats),
    LR_INT("camera.width", camera.width, 32, 4096),
    LR_INT("camera.height", camera.height, 24, 4096),
    LR_INT("camera.fps", camera.fps, 1, 120),
    LR_REAL("camera.hfov_deg", camera.hfov_deg, 20.0, 170.0),
    LR_INT("camera.stall_timeout_ms", camera.stall_timeout_ms, 20, 5000),
    LR_STR("base.port", base.port, check_port),
    LR_REAL("base.max_speed_mps", base.max_speed_mps, 0.0, 1.5),
    LR_REAL("base.max_turn_dps", base.max_turn_dps, 0.0, 300.0),
    LR_INT("base.link_timeout_ms", base.link_timeout_ms, 50, 2000),
    LR_INT("base.reconnect_after_ms", base.reconnect_after_ms, 100, 60000),
    LR_INT("base.connect_timeout_ms", base.connect_timeout_ms, 500, 60000),
    LR_REAL("base.p3at.distance_unit_mm", base.p3at.distance_unit_mm, 0.1, 10.0),
    LR_INT_CHECK("base.p3at.host_baud", base.p3at.host_baud, 0, 115200, check_host_baud),
    LR_BOOL("base.p3at.request_config", base.p3at.request_config),
    LR_REAL("base.p3at.diff_conv_factor", base.p3at.diff_conv_factor, 0.0005, 0.05),
    LR_INT("base.p3at.max_accel_mmps2", base.p3at.max_accel_mmps2, 0, 2000),
    LR_INT("base.can.left_node", base.can.left_node, 1, 127),
    LR_INT("base.can.right_node", base.can.right_node, 1, 127),
    LR_INT("base.can.heartbeat_timeout_ms", base.can.heartbeat_timeout_ms, 20, 5000),
    LR_INT("base.can.heartbeat_period_ms", base.can.heartbeat_period_ms, 10, 2000),
    LR_INT("base.can.sdo_timeout_ms", base.can.sdo_timeout_ms, 5, 2000),
    LR_REAL("base.can.wheel_radius_m", base.can.wheel_radius_m, 0.01, 1.0),
    LR_REAL("base.can.track_m", base.can.track_m, 0.05, 3.0),
    LR_REAL("base.can.counts_per_rev", base.can.counts_per_rev, 1.0, 1e9),
    LR_BOOL("base.can.left_inverted", base.can.left_inverted),
    LR_BOOL("base.can.right_inverted", base.can.right_inverted),
    LR_REAL("safety.stop_distance_m", safety.stop_distance_m, 0.05, 3.0),
    LR_INT("safety.perception_timeout_ms", safety.perception_timeout_ms, 50, 5000),
    LR_REAL("safety.slow_distance_m", safety.slow_distance_m, 0.1, 5.0),
    LR_REAL("safety.turn_margin_m", safety.turn_margin_m, 0.0, 0.5),
    LR_INT("safety.sonar_stale_ms", safety.sonar_stale_ms, 50, 5000),
    LR_INT("safety.ring_stale_ms", safety.ring_stale_ms, 20, 5000),
    LR_INT("safety.clear_hold_ms", safety.clear_hold_ms, 0, 60000),
    LR_INT("safety.sonar_memory_ms", safety.sonar_memory_ms, 0, 5000),
    LR_REAL("safety.blocked_after_s", safety.blocked_after_s, 0.5, 600.0),
    LR_BOOL("safety.vision_cue", safety.vision_cue),
    LR_REAL("safety.vision_kl_threshold_bits", safety.vision_kl_threshold_bits, 0.05, 4.0),
    LR_REAL("safety.vision_learn_margin_m", safety.vision_learn_margin_m, 0.0, 2.0),
    LR_REAL("perception.gate_threshold", perception.gate_threshold, 0.0, 1.0),
    LR_STR("perception.calibration_file", perception.calibration_file, nullptr),
    LR_INT("scheduler.tick_hz", scheduler.tick_hz, 1, 200),
    LR_INT("scheduler.budget_camera_us", scheduler.budget_camera_us, 10, 1000000),
    LR_INT("scheduler.budget_perception_us", scheduler.budget_perception_us, 10, 1000000),
    LR_INT("scheduler.budget_filter_us", scheduler.budget_filter_us, 10, 1000000),
    LR_INT("scheduler.budget_explorer_us", scheduler.budget_explorer_us, 10, 1000000),
    LR_INT("scheduler.budget_base_us", scheduler.budget_base_us, 10, 1000000),
    LR_INT("scheduler.budget_log_us", scheduler.budget_log_us, 10, 1000000),
    LR_BOOL("explorer.branch_memory", explorer.branch_memory),
    LR_REAL("explorer.branch_match_radius_m", explorer.branch_match_radius_m, 0.2, 10.0),
    LR_REAL("explorer.side_memory_radius_m", explorer.side_memory_radius_m, 0.0, 5.0),
    LR_REAL("explorer.sonar_guard_m", explorer.sonar_guard_m, 0.0, 2.0),
    LR_REAL("explorer.sonar_guard_axis_deg", explorer.sonar_guard_axis_deg, 0.0, 45.0),
    LR_REAL("explorer.keep_right_wall_m", explorer.keep_right_wall_m, 0.0, 3.0),
    LR_REAL("explorer.keep_right_min_width_m", explorer.keep_right_min_width_m, 0.0, 10.0),
};

#undef LR_REAL
#undef LR_INT
#undef LR_INT_CHECK
#undef LR_BOOL
#undef LR_STR
#undef LR_LIST

const Key* find_key(const std::string& path) {
  for (const Key& k : kKeys)
    if (path == k.path) return &k;
  return nullptr;
}

bool is_section(const std::string& path) {
  const std::string pre = path + ".";
  for (const Key& k : kKeys)
    if (std::string(k.path).compare(0, pre.size(), pre) == 0) return true;
  return false;
}

std::string known_in(const std::string& section) {
  const std::string pre = section.empty() ? "" : section + ".";
  std::string out;
  std::vector<std::string> seen;
  for (const Key& k : kKeys) {
    std::string p = k.path;
    if (p.compare(0, pre.size(), pre) != 0) continue;
    std::string rest = p.substr(pre.size());
    if (auto dot = rest.find('.'); dot != std::string::npos) rest = "[" + rest.substr(0, dot) + "]";
    bool dup = false;
    for (const auto& s : seen) dup = dup || s == rest;
    if (dup) continue;
    seen.push_back(rest);
    out += (out.empty() ? "" : ", ") + rest;
  }
  return out;
}

const char* type_name(toml::node_type t) {
  switch (t) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a float";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    default: return "nothing";
  }
}
const char* kind_name(Kind k) {
  switch (k) {
    case Kind::integer: return "an integer";
    case Kind::real: return "a number";
    case Kind::boolean: return "a boolean (true or false)";
    case Kind::string: return "a string";
    case Kind::string_list: return "an array of strings";
  }
  return "?";
}

int line_of(const toml::node& n) { return static_cast<int>(n.source().begin.line); }

struct Walker {
  Config& cfg;
  std::vector<ConfigError>& errors;

  void error(const std::string& key, int line, const std::string& msg) { errors.push_back({key, line, msg}); }

  void value(const Key& k, const std::string& path, const toml::node& n) {
    Val v;
    const int line = line_of(n);
    switch (k.kind) {
      case Kind::integer:
        if (!n.is_integer()) return error(path, line, std::string("expected ") + kind_name(k.kind) + ", got " + type_name(n.type()));
        v.i = n.value<int64_t>().value_or(0);
        if (static_cast<double>(v.i) < k.lo || static_cast<double>(v.i) > k.hi)
          return error(path, line, std::to_string(v.i) + " is out of range [" + std::to_string(static_cast<int64_t>(k.lo)) +
                                       ", " + std::to_string(static_cast<int64_t>(k.hi)) + "]");
        break;
      case Kind::real:
        if (!n.is_number()) return error(path, line, std::string("expected ") + kind_name(k.kind) + ", got " + type_name(n.type()));
        v.d = n.value<double>().value_or(0.0);
        if (!std::isfinite(v.d)) return error(path, line, "must be a finite number");
        if (v.d < k.lo || v.d > k.hi)
          return error(path, line, fmt_d(v.d) + " is out of range [" + fmt_d(k.lo) + ", " + fmt_d(k.hi) + "]");
        break;
      case Kind::boolean:
        if (!n.is_boolean()) return error(path, line, std::string("expected ") + kind_name(k.kind) + ", got " + type_name(n.type()));
        v.b = n.value<bool>().value_or(false);
        break;
      case Kind::string:
        if (!n.is_string()) return error(path, line, std::string("expected ") + kind_name(k.kind) + ", got " + type_name(n.type()));
        v.s = n.value<std::string>().value_or("");
        break;
      case Kind::string_list: {
        const toml::array* a = n.as_array();
        if (!a) return error(path, line, std::string("expected ") + kind_name(k.kind) + ", got " + type_name(n.type()));
        for (size_t i = 0; i < a->size(); ++i) {
          const toml::node& e = *a->get(i);
          if (!e.is_string())
            return error(path, line_of(e), "element " + std::to_string(i) + ": expected a string, got " + type_name(e.type()));
          v.list.push_back(e.value<std::string>().value_or(""));
        }
        break;
      }
    }
    if (k.check) {
      const std::string m = k.check(v);
      if (!m.empty()) return error(path, line, m);
    }
    k.set(cfg, v);
  }

  void table(const toml::table& t, const std::string& prefix) {
    for (auto&& [key, node] : t) {
      const std::string path = prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
      const int line = static_cast<int>(key.source().begin.line ? key.source().begin.line : node.source().begin.line);
      if (const Key* k = find_key(path)) {
        value(*k, path, node);
      } else if (is_section(path)) {
        if (const toml::table* sub = node.as_table())
          table(*sub, path);
        else
          error(path, line, std::string("expected a table [") + path + "], got " + type_name(node.type()));
      } else if (node.is_table()) {
        error(path, line, "unknown table [" + path + "] (known here: " + known_in(prefix) + ")");
      } else {
        error(path, line, "unknown key (known here: " + known_in(prefix) + ")");
      }
    }
  }
};

void cross_checks(const Config& c, const std::string& base_dir, std::vector<ConfigError>& errors) {
  const auto resolve = [&](const std::string& p) { return p[0] != '/' && !base_dir.empty() ? base_dir + "/" + p : p; };
  if (c.camera.device.compare(0, 7, "replay:") == 0 && c.camera.device.size() > 7) {
    const std::string dir = resolve(c.camera.device.substr(7));
    if (access(dir.c_str(), R_OK | X_OK) != 0)
      errors.push_back({"camera.device", 0, "cannot read the replay folder '" + dir + "'"});
  }
  // The controller's task budgets must fit in one tick (camera, perception and filter run
  // as one task: the frame and its perception).
  const int tick_us = 1000000 / c.scheduler.tick_hz;
  const int frame_us = c.scheduler.budget_camera_us + c.scheduler.budget_perception_us + c.scheduler.budget_filter_us;
  if (frame_us > tick_us)
    errors.push_back({"scheduler.budget_perception_us", 0,
                      "budget_camera_us + budget_perception_us + budget_filter_us = " + std::to_string(frame_us) +
                          " us does not fit in one tick at tick_hz " + std::to_string(c.scheduler.tick_hz) + " (" +
                          std::to_string(tick_us) + " us)"});
  for (const auto& [key, v] : {std::pair<const char*, int>{"scheduler.budget_explorer_us", c.scheduler.budget_explorer_us},
                               {"scheduler.budget_base_us", c.scheduler.budget_base_us},
                               {"scheduler.budget_log_us", c.scheduler.budget_log_us}})
    if (v > tick_us)
      errors.push_back({key, 0, std::to_string(v) + " us does not fit in one tick at tick_hz " +
                                    std::to_string(c.scheduler.tick_hz) + " (" + std::to_string(tick_us) + " us)"});
  if (c.safety.slow_distance_m <= c.safety.stop_distance_m)
    errors.push_back({"safety.slow_distance_m", 0, fmt_d(c.safety.slow_distance_m) + " must be above safety.stop_distance_m (" +
                                                       fmt_d(c.safety.stop_distance_m) + ")"});
  if (c.base.can.left_node == c.base.can.right_node)
    errors.push_back({"base.can.right_node", 0, "left and right drives have the same node id " + std::to_string(c.base.can.left_node)});
  if (!c.perception.calibration_file.empty()) {
    std::string p = c.perception.calibration_file;
    if (p[0] != '/' && !base_dir.empty()) p = base_dir + "/" + p;
    if (access(p.c_str(), R_OK) != 0)
      errors.push_back({"perception.calibration_file", 0, "cannot read '" + p + "'"});
  }
}

}  // namespace

bool load_config_string(const std::string& text, const std::string& source_name, Config& out,
                        std::vector<ConfigError>& errors) {
  errors.clear();
  Config cfg;
  if (TomlPrescan ps; !toml_prescan(text.data(), text.size(), ps)) {
    errors.push_back({"", ps.line, "non-ASCII character outside a string or comment (TOML allows them only there)"});
    return false;
  }
  toml::parse_result r = toml::parse(text, source_name);
  if (!r) {
    const toml::parse_error& e = r.error();
    errors.push_back({"", static_cast<int>(e.source().begin.line), std::string(e.description())});
    return false;
  }
  Walker w{cfg, errors};
  w.table(r.table(), "");
  // Errors from the cross checks point at the key's line when it is in the file.
  std::vector<ConfigError> cross;
  std::string dir;
  if (auto slash = source_name.rfind('/'); slash != std::string::npos) dir = source_name.substr(0, slash);
  else dir = ".";
  cross_checks(cfg, dir, cross);
  for (ConfigError& e : cross) {
    if (auto n = r.table().at_path(e.key); n) {
      e.line = line_of(*n.node());
    } else if (e.key == "base.can.right_node") {  // the clash is on whichever id the file sets
      if (auto l = r.table().at_path("base.can.left_node"); l) {
        e.key = "base.can.left_node";
        e.line = line_of(*l.node());
      }
    }
    errors.push_back(e);
  }
  std::stable_sort(errors.begin(), errors.end(), [](const ConfigError& a, const ConfigError& b) {
    return (a.line == 0 ? 1 << 30 : a.line) < (b.line == 0 ? 1 << 30 : b.line);
  });
  if (!errors.empty()) return false;
  out = cfg;
  return true;
}

bool load_config_file(const std::string& path, Config& out, std::vector<ConfigError>& errors) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    errors.clear();
    errors.push_back({"", 0, "cannot open the file"});
    return false;
  }
  std::stringstream ss;
  ss << f.rdbuf();
  return load_config_string(ss.str(), path, out, errors);
}

std::string resolve_config_path(const std::string& config_file, const std::string& path) {
  if (path.empty() || path[0] == '/') return path;
  const auto slash = config_file.rfind('/');
  return (slash == std::string::npos ? std::string(".") : config_file.substr(0, slash)) + "/" + path;
}

std::string format_error(const std::string& source, const ConfigError& e) {
  std::string s = source;
  if (e.line > 0) s += ":" + std::to_string(e.line);
  s += ": ";
  if (!e.key.empty()) s += e.key + ": ";
  return s + e.message;
}

std::string dump_effective(const Config& c) {
  std::string out;
  for (const Key& k : kKeys) out += std::string(k.path) + " = " + k.get(c) + "\n";
  return out;
}

}  // namespace lrnav::fw
