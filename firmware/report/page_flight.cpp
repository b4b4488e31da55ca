// SPDX-License-Identifier: MIT
// The flight-recorder section: states with the recorded events as reasons, estimates,
// gate decisions from the tick flags, commands and the odometry path.
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/flight_record.h"
#include "firmware/report/page.h"
#include "firmware/report/svg.h"

namespace lrnav::report {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<double> col(const Columns& c, const char* name) {
  const std::vector<double>* v = c.get(name);
  return v ? *v : std::vector<double>(c.n, kNaN);
}

}  // namespace

std::string section_flight(const FlightLog& f, size_t index, Notes& notes) {
  (void)notes;
  const std::string id = "flight" + std::to_string(index);
  const Columns& k = f.ticks;
  const std::vector<double> t = col(k, "t_s");
  std::string s = "<section id=\"" + id + "\"><h2>Flight recorder: " + esc(f.file) + "</h2>";
  s += "<p class=\"small\">" + esc(f.origin) + ": " + std::to_string(k.n) + " ticks, " + std::to_string(f.tasks.n) +
       " task-statistics records, " + std::to_string(f.events.n) + " events.</p>";

  std::vector<std::string> state(k.n);
  for (size_t i = 0; i < k.n; ++i) {
    const double v = k.at("state", i);
    state[i] = std::isfinite(v) ? "state " + fmt(v) : "state ?";
  }
  std::vector<Segment> segs;
  std::vector<Transition> trans;
  state_runs(t, state, segs, trans);
  // The reason of a transition: the events recorded since the previous tick.
  const std::vector<double> et = col(f.events, "t_s");
  auto event_text = [&](size_t e) {
    const std::string txt = f.events.str("text", e);
    return "event " + fmt(f.events.at("event_code", e)) + "/" + fmt(f.events.at("event_arg", e)) +
           (txt.empty() ? "" : ": " + txt);
  };
  for (Transition& tr : trans) {
    const double lo = tr.row > 0 ? t[tr.row - 1] : -std::numeric_limits<double>::infinity();
    for (size_t e = 0; e < f.events.n; ++e)
      if (et[e] > lo && et[e] <= tr.t) tr.reason += (tr.reason.empty() ? "" : "; ") + event_text(e);
  }
  std::vector<Mark> marks;
  for (size_t e = 0; e < f.events.n; ++e) marks.push_back({et[e], "t=" + fmt(et[e], 6) + " s: " + event_text(e)});
  if (!segs.empty()) s += render_timeline(id + "-states", "State machine (events as ticks)", "t (s)", segs, marks);
  std::vector<std::vector<std::string>> rows;
  for (const Transition& tr : trans) rows.push_back({fmt(tr.t, 6), tr.from, tr.to, tr.reason.empty() ? "—" : tr.reason});
  if (!rows.empty()) s += "<h3>Transitions</h3>" + html_table({"t (s)", "from", "to", "events since the previous tick"}, rows);
  rows.clear();
  for (size_t e = 0; e < f.events.n; ++e)
    rows.push_back({fmt(et[e], 6), fmt(f.events.at("state", e)), fmt(f.events.at("event_code", e)),
                    fmt(f.events.at("event_arg", e)), f.events.str("text", e)});
  if (!rows.empty()) s += "<h3>Events</h3>" + html_table({"t (s)", "state", "code", "arg", "text"}, rows);

  if (k.n == 0) return s + "</section>";
  Plot h;
  h.id = id + "-heading";
  h.title = "Heading: fused per frame and filtered";
  h.xlabel = "t (s)";
  h.ylabel = "heading ° (+ = turned right)";
  h.series.push_back({"fused", "#d62728", t, col(k, "heading_raw_deg"), Series::Style::line, 1.0, false});
  h.series.push_back({"filtered", "#000", t, col(k, "heading_deg"), Series::Style::line, 2.0, false});
  // Only where the tick says the estimate is valid.
  const std::vector<double> flags = col(k, "flags");
  for (size_t i = 0; i < k.n; ++i)
    if (std::isfinite(flags[i]) && !(static_cast<unsigned>(flags[i]) & kFlightHeadingValid)) h.series[1].y[i] = kNaN;
  s += render_plot(h);
  Plot d;
  d.id = id + "-distance";
  d.title = "Filtered distance to the end of the corridor";
  d.xlabel = "t (s)";
  d.ylabel = "metres";
  d.series.push_back({"filtered", "#000", t, col(k, "distance_m"), Series::Style::line, 2.0, false});
  for (size_t i = 0; i < k.n; ++i)
    if (std::isfinite(flags[i]) && !(static_cast<unsigned>(flags[i]) & kFlightDistanceValid)) d.series[0].y[i] = kNaN;
  s += render_plot(d);

  std::vector<Segment> gsegs;
  size_t counts[3] = {0, 0, 0};
  const std::vector<std::string> labels = {"processed", "gated (measures skipped)", "invalid frame"};
  for (size_t i = 0; i < k.n; ++i) {
    if (!std::isfinite(flags[i]) || !std::isfinite(t[i])) continue;
    const auto fl = static_cast<unsigned>(flags[i]);
    const size_t g = !(fl & kFlightFrameValid) ? 2 : (fl & kFlightGated) ? 1 : 0;
    ++counts[g];
    const double t_end = i + 1 < k.n && std::isfinite(t[i + 1]) ? t[i + 1] : t[i];
    if (!gsegs.empty() && gsegs.back().label == labels[g]) gsegs.back().t1 = t_end;
    else gsegs.push_back({t[i], t_end, labels[g]});
  }
  s += render_timeline(id + "-gate",
                       "Gate decisions: " + std::to_string(counts[0]) + " processed, " + std::to_string(counts[1]) +
                           " gated, " + std::to_string(counts[2]) + " invalid",
                       "t (s)", gsegs, {}, labels, {"#2ca02c", "#bbbbbb", "#d62728"});
  Plot v;
  v.id = id + "-commands";
  v.title = "Commands: speed and turn rate";
  v.xlabel = "t (s)";
  v.ylabel = "m/s and (turn rate)/100 °/s";
  v.series.push_back({"v (m/s)", "#1f77b4", t, col(k, "cmd_v_mps"), Series::Style::line, 1.5, false});
  std::vector<double> w = col(k, "cmd_w_dps");
  for (double& e : w) e /= 100.0;
  v.series.push_back({"w / 100 (°/s)", "#ff7f0e", t, w, Series::Style::line, 1.2, false});
  s += render_plot(v);
  // Odometry (REP-103: x forward, y left) drawn with +x to the right of the start heading.
  std::vector<double> mx = col(k, "odom_y_m"), mz = col(k, "odom_x_m");
  for (double& e : mx) e = -e;
  s += render_map(id + "-odom", "Odometry path (start heading up)", {}, mx, mz, {}, 960, 420);
  s += "</section>";
  return s;
}

}  // namespace lrnav::report
