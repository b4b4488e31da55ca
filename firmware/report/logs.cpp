// SPDX-License-Identifier: MIT
#include "firmware/report/logs.h"

#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <algorithm>
#include <cstring>
#include <limits>
#include <toml++/toml.h>

#include "drivers/os/flight_recorder.h"

namespace lrnav::report {
namespace {

constexpr size_t kMaxFileBytes = size_t{1} << 30;

bool has_all(const std::vector<std::string>& h, std::initializer_list<const char*> names) {
  for (const char* n : names) {
    bool found = false;
    for (const std::string& c : h) found = found || c == n;
    if (!found) return false;
  }
  return true;
}

std::vector<std::string> missing_of(const Columns& c, std::initializer_list<const char*> names) {
  std::vector<std::string> m;
  for (const char* n : names)
    if (!c.has(n)) m.emplace_back(n);
  return m;
}

void note_missing(const Columns& c, std::initializer_list<const char*> names, Notes& notes) {
  const std::vector<std::string> m = missing_of(c, names);
  if (m.empty()) return;
  std::string s = "missing column";
  s += m.size() > 1 ? "s " : " ";
  for (size_t i = 0; i < m.size(); ++i) s += (i ? ", " : "") + m[i];
  s += ": what needs them is left out";
  notes.add(c.file, c.first_line, s);
}

const std::vector<std::string> kReplayNumeric = {
    "frame", "valid", "gated", "heading_deg", "heading_raw_deg", "col_entropy", "col_symmetry", "col_phase",
    "col_vp", "col_lights", "distance_m", "dist_ttc_m", "dist_jeffrey_m", "dist_entropy_m", "proc_us", "vp_x",
    "vp_y", "left_a", "left_b", "right_a", "right_b", "width_m", "lateral_m"};
const std::vector<std::string> kSimNumeric = {"t_s", "x_m", "z_m", "yaw_deg", "v_mps", "w_dps", "heading_deg",
                                              "distance_m", "collision"};
const std::vector<std::string> kFlightNumeric = {
    "seq", "t_s", "state", "flags", "heading_deg", "heading_raw_deg", "distance_m", "entropy", "cmd_v_mps",
    "cmd_w_dps", "odom_x_m", "odom_y_m", "odom_theta_deg", "faults", "count", "overruns", "skips", "mean_us",
    "max_us", "event_code", "event_arg"};
const std::vector<std::string> kTruthNumeric = {"frame", "t_s", "x_m", "z_m", "yaw_deg", "dist_to_end_m",
                                                "vp_col_px", "lateral_m", "width_m"};

// Splits flight-recorder rows (CSV or decoded binary) by kind.
void split_flight(const Columns& all, FlightLog& out) {
  auto init = [&](Columns& c) {
    c.file = all.file;
    c.first_line = all.first_line;
    for (const auto& [k, v] : all.num) c.num[k];
    for (const auto& [k, v] : all.text) c.text[k];
  };
  init(out.ticks);
  init(out.tasks);
  init(out.events);
  for (size_t i = 0; i < all.n; ++i) {
    const std::string kind = all.str("kind", i);
    Columns* dst = kind == "tick" ? &out.ticks : kind == "task" ? &out.tasks : kind == "event" ? &out.events : nullptr;
    if (!dst) continue;
    for (const auto& [k, v] : all.num) dst->num[k].push_back(v[i]);
    for (const auto& [k, v] : all.text) dst->text[k].push_back(v[i]);
    dst->line.push_back(all.line[i]);
    ++dst->n;
  }
}

bool load_flight_binary(const std::string& path, Inputs& in, Notes& notes) {
  os::FlightReadResult res;
  const Status s = os::read_flight_file(path.c_str(), res);
  if (!s.ok()) {
    notes.add(path, 0,
              std::string("flight-recorder file could not be read: ") +
                  (s.code == Errc::corrupt ? "bad header" : errc_name(s.code)) +
                  (s.sys_errno ? std::string(": ") + std::strerror(s.sys_errno) : std::string()));
    return false;
  }
  Columns all;
  all.file = path;
  for (const std::string& k : kFlightNumeric) all.num[k];
  for (const char* k : {"kind", "task", "text"}) all.text[k];
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const FlightRecord& r : res.records) {
    auto put = [&](const char* k, double v) { all.num[k].push_back(v); };
    put("seq", r.sequence);
    put("t_s", static_cast<double>(r.t_us) * 1e-6);
    put("state", r.state);
    put("flags", r.flags);
    const bool tick = r.kind == FlightKind::tick, task = r.kind == FlightKind::task_stats,
               ev = r.kind == FlightKind::event;
    put("heading_deg", tick ? r.tick.heading_deg : nan);
    put("heading_raw_deg", tick ? r.tick.heading_raw_deg : nan);
    put("distance_m", tick ? r.tick.distance_m : nan);
    put("entropy", tick ? r.tick.entropy : nan);
    put("cmd_v_mps", tick ? r.tick.cmd_v_mps : nan);
    put("cmd_w_dps", tick ? r.tick.cmd_w_dps : nan);
    put("odom_x_m", tick ? r.tick.odom_x_m : nan);
    put("odom_y_m", tick ? r.tick.odom_y_m : nan);
    put("odom_theta_deg", tick ? r.tick.odom_theta_deg : nan);
    put("faults", tick ? r.tick.faults : nan);
    put("count", task ? r.task.count : nan);
    put("overruns", task ? r.task.overruns : nan);
    put("skips", task ? r.task.skips : nan);
    put("mean_us", task ? r.task.mean_us : nan);
    put("max_us", task ? r.task.max_us : nan);
    put("event_code", ev ? r.event.code : nan);
    put("event_arg", ev ? r.event.arg : nan);
    all.text["kind"].push_back(tick ? "tick" : task ? "task" : "event");
    all.text["task"].push_back(task ? std::string(r.task.name, strnlen(r.task.name, sizeof r.task.name)) : "");
    all.text["text"].push_back(ev ? std::string(r.event.text, strnlen(r.event.text, sizeof r.event.text)) : "");
    all.line.push_back(0);
    ++all.n;
  }
  FlightLog f;
  f.file = path;
  f.origin = "binary recorder file, " + std::to_string(res.slots) + " slots, " + std::to_string(res.records.size()) +
             " intact records";
  if (res.torn) notes.add(path, 0, std::to_string(res.torn) + " damaged records (CRC or magic wrong) were skipped");
  if (res.gaps) notes.add(path, 0, std::to_string(res.gaps) + " sequence numbers are missing inside the range read");
  if (res.records.empty()) {
    notes.add(path, 0, "flight-recorder file holds no intact record");
    return false;
  }
  split_flight(all, f);
  in.flights.push_back(std::move(f));
  in.read_ok.push_back(path + ": flight recorder (" + in.flights.back().origin + ")");
  return true;
}

}  // namespace

const char* kind_name(LogKind k) {
  switch (k) {
    case LogKind::replay: return "replay";
    case LogKind::sim: return "sim";
    case LogKind::flight: return "flight recorder";
    case LogKind::truth: return "truth";
    case LogKind::summary: return "sim summary";
    case LogKind::world: return "world";
    case LogKind::unknown: break;
  }
  return "unknown";
}

LogKind classify_header(const std::vector<std::string>& h) {
  if (has_all(h, {"seq", "t_s", "kind"})) return LogKind::flight;
  if (has_all(h, {"frame"}))
    for (const char* c : {"heading_deg", "heading_raw_deg", "col_entropy", "col_symmetry", "col_phase", "col_vp",
                          "col_lights", "dist_ttc_m", "proc_us"})
      if (has_all(h, {c})) return LogKind::replay;
  if (has_all(h, {"t_s", "x_m", "z_m", "state"})) return LogKind::sim;
  if (has_all(h, {"frame", "yaw_deg"})) return LogKind::truth;
  return LogKind::unknown;
}

const std::vector<double>* Columns::get(const std::string& name) const {
  const auto it = num.find(name);
  return it == num.end() ? nullptr : &it->second;
}

double Columns::at(const std::string& name, size_t i) const {
  const std::vector<double>* v = get(name);
  return v && i < v->size() ? (*v)[i] : std::numeric_limits<double>::quiet_NaN();
}

std::string Columns::str(const std::string& name, size_t i) const {
  const auto it = text.find(name);
  return it != text.end() && i < it->second.size() ? it->second[i] : std::string();
}

Columns to_columns(const Table& t, const std::string& file, const std::vector<std::string>& numeric, Notes& notes) {
  Columns c;
  c.file = file;
  c.first_line = t.header_line;
  c.n = t.size();
  c.line = t.row_line;
  Notes quiet;
  for (size_t k = 0; k < t.header.size(); ++k) {
    const std::string& name = t.header[k];
    if (c.num.count(name)) {
      notes.add(file, t.header_line, "column '" + name + "' appears twice; the first is used");
      continue;
    }
    const bool checked = std::find(numeric.begin(), numeric.end(), name) != numeric.end();
    c.num[name] = numeric_column(t, name, file, checked ? notes : quiet);
    std::vector<std::string>& txt = c.text[name];
    txt.reserve(t.size());
    for (size_t i = 0; i < t.size(); ++i) txt.push_back(t.cell(i, static_cast<int>(k)));
  }
  return c;
}

bool is_file(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}
bool is_dir(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}
std::string dir_name(const std::string& p) {
  const size_t s = p.find_last_of('/');
  if (s == std::string::npos) return ".";
  return s == 0 ? "/" : p.substr(0, s);
}

bool read_file(const std::string& path, std::string& out, Notes& notes) {
  if (is_dir(path)) {
    notes.add(path, 0, "is a directory, not a log file");
    return false;
  }
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) {
    notes.add(path, 0, std::string("cannot open: ") + std::strerror(errno));
    return false;
  }
  out.clear();
  char buf[65536];
  size_t got;
  while ((got = std::fread(buf, 1, sizeof buf, f)) > 0) {
    out.append(buf, got);
    if (out.size() > kMaxFileBytes) {
      notes.add(path, 0, "larger than 1 GiB; only the first 1 GiB is read");
      break;
    }
  }
  const bool err = std::ferror(f) != 0;
  const int e = errno;
  std::fclose(f);
  if (err) {
    notes.add(path, 0, std::string("read error: ") + std::strerror(e) + (out.empty() ? "" : "; the part read is used"));
    return !out.empty();
  }
  return true;
}

bool load_world(const std::string& path, World& out, Notes& notes) {
  out = World{};
  out.file = path;
  toml::parse_result parsed = toml::parse_file(path);
  if (!parsed) {
    const toml::parse_error& e = parsed.error();
    notes.add(path, static_cast<long>(e.source().begin.line), std::string("world file: ") + std::string(e.description()));
    return false;
  }
  const toml::table& tbl = parsed.table();
  if (const toml::table* r = tbl["robot"].as_table()) {
    out.x = (*r)["x"].value<double>().value_or(0.0);
    out.z = (*r)["z"].value<double>().value_or(0.0);
    out.yaw_deg = (*r)["yaw_deg"].value<double>().value_or(0.0);
  }
  const toml::array* arr = tbl["corridor"].as_array();
  if (!arr || arr->empty()) {
    notes.add(path, 0, "world file has no [[corridor]] table");
    return false;
  }
  for (size_t i = 0; i < arr->size(); ++i) {
    const toml::table* c = (*arr)[i].as_table();
    const long line = c ? static_cast<long>(c->source().begin.line) : 0;
    const auto x0 = c ? (*c)["x0"].value<double>() : std::nullopt;
    const auto z0 = c ? (*c)["z0"].value<double>() : std::nullopt;
    const auto x1 = c ? (*c)["x1"].value<double>() : std::nullopt;
    const auto z1 = c ? (*c)["z1"].value<double>() : std::nullopt;
    if (!x0 || !z0 || !x1 || !z1 || !std::isfinite(*x0 + *z0 + *x1 + *z1)) {
      notes.add(path, line, "corridor " + std::to_string(i + 1) + " needs numbers x0, z0, x1, z1; skipped");
      continue;
    }
    out.corridors.push_back({*x0, *z0, *x1, *z1});
  }
  return !out.corridors.empty();
}

bool load_truth(const std::string& path, Columns& out, Notes& notes) {
  std::string text;
  if (!read_file(path, text, notes)) return false;
  std::vector<Table> tables = parse_csv(text, path, notes);
  for (const Table& t : tables) {
    if (classify_header(t.header) == LogKind::truth) {
      out = to_columns(t, path, kTruthNumeric, notes);
      return true;
    }
  }
  notes.add(path, 0, "not a truth.csv (needs columns frame and yaw_deg)");
  return false;
}

bool load_log(const std::string& path, Inputs& in, Notes& notes) {
  std::string text;
  if (!read_file(path, text, notes)) return false;
  if (text.empty()) {
    notes.add(path, 0, "empty file");
    return false;
  }
  if (text.compare(0, 8, "LRNAVFR1") == 0) return load_flight_binary(path, in, notes);
  const bool toml_name = path.size() > 5 && path.compare(path.size() - 5, 5, ".toml") == 0;
  const bool json_name = path.size() > 5 && path.compare(path.size() - 5, 5, ".json") == 0;
  const size_t first = text.find_first_not_of(" \t\r\n");
  if (!toml_name && first != std::string::npos && (text[first] == '{' || (json_name && text[first] == '['))) {
    Summary s;
    s.file = path;
    std::string err;
    if (!parse_json(text, s.json, err)) {
      notes.add(path, 0, "JSON summary: " + err);
      return false;
    }
    in.summaries.push_back(std::move(s));
    in.read_ok.push_back(path + ": sim summary (JSON)");
    return true;
  }
  if (toml_name || text.find("[[corridor]]") != std::string::npos) {
    World w;
    if (!load_world(path, w, notes)) return false;
    in.worlds.push_back(std::move(w));
    in.read_ok.push_back(path + ": world");
    return true;
  }
  std::vector<Table> tables = parse_csv(text, path, notes);
  if (tables.empty()) {
    notes.add(path, 0, "no CSV header found: not a log lrnav report knows");
    return false;
  }
  bool any = false;
  for (const Table& t : tables) {
    const LogKind k = classify_header(t.header);
    const std::string where = path + (tables.size() > 1 ? " (line " + std::to_string(t.header_line) + ")" : "");
    if (k == LogKind::unknown) {
      notes.add(path, t.header_line,
                "header '" + t.header[0] + "," + (t.header.size() > 1 ? t.header[1] : "") +
                    ",...' is not a replay, sim, flight-recorder or truth log; its " + std::to_string(t.size()) +
                    " rows are skipped");
      continue;
    }
    if (t.size() == 0) {
      notes.add(path, t.header_line, std::string(kind_name(k)) + " header with no rows");
      continue;
    }
    any = true;
    in.read_ok.push_back(where + ": " + kind_name(k) + " log, " + std::to_string(t.size()) + " rows");
    switch (k) {
      case LogKind::replay: {
        ReplayLog r;
        r.c = to_columns(t, path, kReplayNumeric, notes);
        note_missing(r.c, {"frame", "valid", "gated", "heading_deg", "heading_raw_deg", "col_entropy", "col_symmetry",
                           "col_phase", "col_vp", "col_lights", "distance_m", "dist_ttc_m", "dist_jeffrey_m",
                           "dist_entropy_m", "proc_us"},
                     notes);
        in.replays.push_back(std::move(r));
        break;
      }
      case LogKind::sim: {
        SimLog s;
        s.c = to_columns(t, path, kSimNumeric, notes);
        note_missing(s.c, {"yaw_deg", "v_mps", "w_dps", "heading_deg", "distance_m", "collision"}, notes);
        in.sims.push_back(std::move(s));
        break;
      }
      case LogKind::flight: {
        FlightLog f;
        f.file = path;
        f.origin = "CSV of lrnav log";
        split_flight(to_columns(t, path, kFlightNumeric, notes), f);
        in.flights.push_back(std::move(f));
        break;
      }
      case LogKind::truth: in.truths.push_back(to_columns(t, path, kTruthNumeric, notes)); break;
      default: break;
    }
  }
  return any;
}

}  // namespace lrnav::report
