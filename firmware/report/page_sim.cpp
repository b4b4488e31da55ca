// SPDX-License-Identifier: MIT
// The sim section: the top-down trajectory over the world's corridors with collisions and
// turns, the state timeline with the reason of every transition, and the controller's
// estimates and commands over time.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <map>

#include "firmware/report/page.h"
#include "firmware/report/svg.h"

namespace lrnav::report {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<double> col(const Columns& c, const char* name) {
  const std::vector<double>* v = c.get(name);
  return v ? *v : std::vector<double>(c.n, kNaN);
}

bool is_turn(const std::string& state) {
  std::string l;
  for (char ch : state) l.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(ch))));
  return l.find("turn") != std::string::npos;
}

}  // namespace

std::string section_sim(const SimLog& sl, size_t index, Notes& notes) {
  (void)notes;
  const Columns& c = sl.c;
  const std::string id = "sim" + std::to_string(index);
  const std::vector<double> t = col(c, "t_s"), x = col(c, "x_m"), z = col(c, "z_m");
  std::vector<std::string> state(c.n);
  for (size_t i = 0; i < c.n; ++i) state[i] = c.str("state", i);
  std::vector<Segment> segs;
  std::vector<Transition> trans;
  state_runs(t, state, segs, trans);
  const char* reason_col = c.text.count("reason") ? "reason" : c.text.count("event") ? "event" : nullptr;
  for (Transition& tr : trans)
    if (reason_col) {
      tr.reason = c.str(reason_col, tr.row);
      if (tr.reason.empty() && tr.row > 0) tr.reason = c.str(reason_col, tr.row - 1);
    }

  std::vector<MapMark> marks;
  if (c.n && std::isfinite(x[0]) && std::isfinite(z[0])) marks.push_back({x[0], z[0], MapMark::Kind::start, "start"});
  size_t turns = 0, collisions = 0;
  for (const Transition& tr : trans) {
    const bool turn = is_turn(tr.to);
    turns += turn ? 1 : 0;
    marks.push_back({x[tr.row], z[tr.row], turn ? MapMark::Kind::turn : MapMark::Kind::transition,
                     "t=" + fmt(tr.t) + " s: " + tr.from + " → " + tr.to + (tr.reason.empty() ? "" : " (" + tr.reason + ")")});
  }
  const std::vector<double> coll = col(c, "collision");
  for (size_t i = 0; i < c.n; ++i) {
    const bool now = std::isfinite(coll[i]) && coll[i] != 0;
    const bool before = i > 0 && std::isfinite(coll[i - 1]) && coll[i - 1] != 0;
    if (now && !before) {
      ++collisions;
      marks.push_back({x[i], z[i], MapMark::Kind::collision, "collision at t=" + fmt(t[i]) + " s"});
    }
  }
  double travelled = 0;
  for (size_t i = 1; i < c.n; ++i)
    if (std::isfinite(x[i] + z[i] + x[i - 1] + z[i - 1])) travelled += std::hypot(x[i] - x[i - 1], z[i] - z[i - 1]);

  std::string s = "<section id=\"" + id + "\"><h2>Simulation: " + esc(c.file) + "</h2>";
  const double t0 = c.n ? t.front() : kNaN, t1 = c.n ? t.back() : kNaN;
  s += html_table({"figure", "value"},
                  {{"simulated time", fmt(t1 - t0, 4) + " s"},
                   {"control ticks", std::to_string(c.n)},
                   {"distance travelled", fmt(travelled, 4) + " m"},
                   {"collisions", std::to_string(collisions)},
                   {"state transitions", std::to_string(trans.size())},
                   {"turns (transitions into a turning state)", std::to_string(turns)},
                   {"world", sl.has_world ? sl.world.file + " (" + std::to_string(sl.world.corridors.size()) + " corridors)"
                                          : "not given (--world FILE draws the corridors)"}});
  s += render_map(id + "-map", "Top-down trajectory (true pose)", sl.has_world ? sl.world.corridors : std::vector<Rect>{}, x, z,
                  marks);

  std::vector<Mark> tm;
  std::vector<std::vector<std::string>> rows;
  for (const Transition& tr : trans) {
    tm.push_back({tr.t, "t=" + fmt(tr.t) + " s: " + tr.from + " → " + tr.to + (tr.reason.empty() ? "" : " (" + tr.reason + ")")});
    rows.push_back({fmt(tr.t, 6), tr.from, tr.to, tr.reason.empty() ? (reason_col ? "—" : "(no reason column)") : tr.reason,
                    fmt(x[tr.row], 4) + ", " + fmt(z[tr.row], 4)});
  }
  s += render_timeline(id + "-states", "State machine", "t (s)", segs, tm);
  std::map<std::string, double> time_in;
  for (const Segment& g : segs) time_in[g.label] += g.t1 - g.t0;
  std::vector<std::vector<std::string>> trows;
  for (const auto& [k, v] : time_in) trows.push_back({k, fmt(v, 4) + " s", fmt(100 * v / std::max(1e-9, t1 - t0), 3) + "%"});
  s += "<h3>Time in each state</h3>" + html_table({"state", "time", "share"}, trows);
  s += "<h3>Transitions</h3>" + html_table({"t (s)", "from", "to", "reason", "x, z (m)"}, rows);

  Plot h;
  h.id = id + "-heading";
  h.title = "Heading to the corridor axis: filtered estimate against the truth";
  h.xlabel = "t (s)";
  h.ylabel = "degrees";
  if (c.has("heading_deg")) h.series.push_back({"filtered heading", "#000", t, col(c, "heading_deg"), Series::Style::line, 1.5, false});
  if (c.has("yaw_deg")) {
    // Corridors are axis-aligned, so the true heading to the corridor axis is the yaw to
    // the nearest axis, in (-45, 45].
    std::vector<double> rel = col(c, "yaw_deg");
    for (double& y : rel)
      if (std::isfinite(y)) y -= 90.0 * std::round(y / 90.0);
    h.series.push_back({"true (yaw to the nearest axis)", "#e377c2", t, rel, Series::Style::line, 1.5, true});
  }
  if (!h.series.empty()) s += render_plot(h);
  Plot d;
  d.id = id + "-distance";
  d.title = "Filtered distance to the end of the corridor";
  d.xlabel = "t (s)";
  d.ylabel = "metres";
  if (c.has("distance_m")) {
    d.series.push_back({"filtered distance", "#000", t, col(c, "distance_m"), Series::Style::line, 1.5, false});
    s += render_plot(d);
  }
  Plot v;
  v.id = id + "-commands";
  v.title = "Speed and turn rate";
  v.xlabel = "t (s)";
  v.ylabel = "m/s and (turn rate)/100 °/s";
  if (c.has("v_mps")) v.series.push_back({"v (m/s)", "#1f77b4", t, col(c, "v_mps"), Series::Style::line, 1.5, false});
  if (c.has("w_dps")) {
    std::vector<double> w = col(c, "w_dps");
    for (double& e : w) e /= 100.0;
    v.series.push_back({"w / 100 (°/s)", "#ff7f0e", t, w, Series::Style::line, 1.2, false});
  }
  if (!v.series.empty()) s += render_plot(v);
  s += "</section>";
  return s;
}

}  // namespace lrnav::report
