// SPDX-License-Identifier: MIT
// The replay section: heading and distance per measure against truth, gate decisions,
// per-frame CPU, corridor geometry, the frame strip and the eval figures.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "firmware/report/frames.h"
#include "firmware/report/metrics.h"
#include "firmware/report/page.h"
#include "firmware/report/png.h"
#include "firmware/report/svg.h"

namespace lrnav::report {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Measure {
  const char* col;
  const char* label;
  const char* colour;
};
// Colours shared by the heading plot and the frame overlays.
constexpr Measure kMeasures[] = {{"col_entropy", "entropy", "#1f77b4"},
                                 {"col_symmetry", "symmetry", "#2ca02c"},
                                 {"col_phase", "phase", "#9467bd"},
                                 {"col_vp", "vanishing pt", "#17becf"},
                                 {"col_lights", "lights", "#ff7f0e"}};
struct DistMeasure {
  const char* col;
  const char* label;
  const char* colour;
};
constexpr DistMeasure kDist[] = {
    {"dist_ttc_m", "time to collision", "#1f77b4"},
    {"dist_jeffrey_m", "Jeffrey divergence", "#2ca02c"},
    {"dist_entropy_m", "entropy difference", "#9467bd"}};

// Truth joined to the replay rows by frame number.
struct Joined {
  std::vector<double> frame, yaw, dist, lateral, width, vp_col32;
};

Joined join_truth(const ReplayLog& r) {
  Joined j;
  const size_t n = r.c.n;
  j.frame.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const double f = r.c.at("frame", i);
    j.frame[i] = std::isfinite(f) ? f : static_cast<double>(i);
  }
  j.yaw.assign(n, kNaN);
  j.dist.assign(n, kNaN);
  j.lateral.assign(n, kNaN);
  j.width.assign(n, kNaN);
  j.vp_col32.assign(n, kNaN);
  if (!r.has_truth) return j;
  std::map<long, size_t> row_of;
  for (size_t i = 0; i < r.truth.n; ++i) {
    const double f = r.truth.at("frame", i);
    if (std::isfinite(f)) row_of[std::lround(f)] = i;
  }
  for (size_t i = 0; i < n; ++i) {
    const auto it = row_of.find(std::lround(j.frame[i]));
    if (it == row_of.end()) continue;
    const size_t t = it->second;
    j.yaw[i] = r.truth.at("yaw_deg", t);
    j.dist[i] = r.truth.at("dist_to_end_m", t);
    j.lateral[i] = r.truth.at("lateral_m", t);
    j.width[i] = r.truth.at("width_m", t);
    const double vp = r.truth.at("vp_col_px", t);
    j.vp_col32[i] = std::isfinite(vp) ? (vp - 2.0) / 5.0 : kNaN;  // 160-pixel to 32-pixel columns
  }
  return j;
}

std::vector<double> column_or_nan(const Columns& c, const char* name) {
  const std::vector<double>* v = c.get(name);
  return v ? *v : std::vector<double>(c.n, kNaN);
}

std::string pct(double f) { return fmt(100.0 * f, 3) + "%"; }

// Gate decision of row i: processed, gated (skipped) or invalid frame.
std::string gate_label(const Columns& c, size_t i) {
  const double valid = c.at("valid", i), gated = c.at("gated", i);
  if (std::isfinite(valid) && valid == 0) return "invalid frame";
  if (std::isfinite(gated) && gated != 0) return "gated (measures skipped)";
  return "processed";
}

std::string frame_tile(const ReplayLog& r, const Joined& j, size_t i, const std::string& path, Notes& notes) {
  Frame32 f;
  std::string err;
  if (!load_frame32(path, f, err)) {
    notes.add(path, 0, "frame for the strip: " + err);
    return "";
  }
  const Columns& c = r.c;
  std::string s = "<div class=\"tile\"><svg class=\"frame\" xmlns=\"http://www.w3.org/2000/svg\" width=\"256\" "
                  "height=\"192\" viewBox=\"-0.5 -0.5 32 24\">";
  s += "<image x=\"-0.5\" y=\"-0.5\" width=\"32\" height=\"24\" preserveAspectRatio=\"none\" "
       "style=\"image-rendering:pixelated\" href=\"" +
       png_data_uri(f.px.data(), 32, 24, 1) + "\"/>";
  auto line = [](double x1, double y1, double x2, double y2, const char* colour, double w, const std::string& title,
                 bool dashed = false) {
    return "<line x1=\"" + fmt(x1, 5) + "\" y1=\"" + fmt(y1, 5) + "\" x2=\"" + fmt(x2, 5) + "\" y2=\"" + fmt(y2, 5) +
           "\" stroke=\"" + colour + "\" stroke-width=\"" + fmt(w) + "\" vector-effect=\"non-scaling-stroke\"" +
           (dashed ? " stroke-dasharray=\"4 3\"" : "") + "><title>" + xml_escape(title) + "</title></line>";
  };
  const double vx = c.at("vp_x", i), vy = c.at("vp_y", i);
  const double la = c.at("left_a", i), lb = c.at("left_b", i), ra = c.at("right_a", i), rb = c.at("right_b", i);
  if (std::isfinite(vx) && std::isfinite(vy)) {
    s += line(vx, -0.5, vx, 23.5, "#ffff00", 2, "orientation line x=" + fmt(vx));
    if (std::isfinite(la) && std::isfinite(lb))
      s += line(-0.5, la * -0.5 + lb, vx, la * vx + lb, "#ffff00", 2, "left wall-floor boundary y=" + fmt(la) + "x+" + fmt(lb));
    if (std::isfinite(ra) && std::isfinite(rb))
      s += line(vx, ra * vx + rb, 31.5, ra * 31.5 + rb, "#ffff00", 2,
                "right wall-floor boundary y=" + fmt(ra) + "x+" + fmt(rb));
    s += "<circle cx=\"" + fmt(vx) + "\" cy=\"" + fmt(vy) + "\" r=\"0.5\" fill=\"#ffff00\"><title>vanishing point</title></circle>";
  }
  for (const Measure& m : kMeasures) {
    const double col = c.at(m.col, i);
    if (std::isfinite(col) && col >= -0.5 && col <= 31.5)
      s += line(col, -0.5, col, 23.5, m.colour, 1.5, std::string(m.label) + " column " + fmt(col));
  }
  if (std::isfinite(j.vp_col32[i]))
    s += "<path d=\"M" + fmt(j.vp_col32[i] - 0.8) + " -0.5h1.6l-0.8 1.4z\" fill=\"#fff\" stroke=\"#000\" "
         "stroke-width=\"0.1\"><title>true vanishing point column " + fmt(j.vp_col32[i]) + "</title></path>";
  s += "</svg>";
  s += "frame " + fmt(j.frame[i], 6) + " · " + esc(gate_label(c, i));
  const double h = c.at("heading_deg", i), hr = c.at("heading_raw_deg", i);
  s += "<br>heading " + (std::isfinite(h) ? fmt(h, 3) + "°" : "—") + ", fused " +
       (std::isfinite(hr) ? fmt(hr, 3) + "°" : "—");
  if (std::isfinite(j.yaw[i])) s += ", truth " + fmt(j.yaw[i], 3) + "°";
  const double d = c.at("distance_m", i);
  s += "<br>distance " + (std::isfinite(d) ? fmt(d, 3) + " m" : "—");
  if (std::isfinite(j.dist[i])) s += ", truth " + fmt(j.dist[i], 3) + " m";
  s += "</div>";
  return s;
}

// The frame file of row i, or "" when none can be found.
std::string frame_path(const ReplayLog& r, const std::vector<std::string>& listing, size_t i) {
  const std::string file = r.c.str("file", i);
  if (!file.empty()) {
    if (file.find('/') != std::string::npos) {
      if (is_file(file)) return file;
      const std::string rel = dir_name(r.c.file) + "/" + file;
      if (file[0] != '/' && is_file(rel)) return rel;
    }
    if (!r.frames_dir.empty()) {
      const size_t slash = file.find_last_of('/');
      const std::string p = r.frames_dir + "/" + (slash == std::string::npos ? file : file.substr(slash + 1));
      if (is_file(p)) return p;
    }
  }
  if (!listing.empty()) {
    const double f = r.c.at("frame", i);
    const long k = std::isfinite(f) ? std::lround(f) : static_cast<long>(i);
    if (k >= 0 && static_cast<size_t>(k) < listing.size()) return listing[static_cast<size_t>(k)];
  }
  return "";
}

std::string strip(const ReplayLog& r, const Joined& j, const Options& opt, Notes& notes) {
  const std::vector<std::string> listing = r.frames_dir.empty() ? std::vector<std::string>{} : list_frames(r.frames_dir);
  std::vector<size_t> rows;
  std::vector<bool> reachable(r.c.n);
  size_t n_reachable = 0;
  for (size_t i = 0; i < r.c.n; ++i) {
    reachable[i] = !frame_path(r, listing, i).empty();
    n_reachable += reachable[i] ? 1 : 0;
  }
  if (n_reachable == 0) {
    if (r.frames_dir.empty() && !r.c.has("file"))
      return "<p class=\"small\">No frames: give --frames DIR to see them.</p>";
    notes.add(r.c.file, 0,
              "no frame file of this log could be found" +
                  (r.frames_dir.empty() ? std::string(" (the file column holds no readable path; give --frames DIR)")
                                        : " in " + r.frames_dir));
    return "<p class=\"small\">No frame file could be found.</p>";
  }
  if (!opt.moments.empty()) {
    for (long m : opt.moments) {
      bool found = false;
      for (size_t i = 0; i < r.c.n && !found; ++i)
        if (std::lround(j.frame[i]) == m && reachable[i]) {
          rows.push_back(i);
          found = true;
        }
      if (!found) notes.add(r.c.file, 0, "--moments: frame " + std::to_string(m) + " is not in this log or has no file");
    }
  } else {
    std::vector<size_t> cand;
    for (size_t i = 0; i < r.c.n; ++i)
      if (reachable[i]) cand.push_back(i);
    const size_t k = std::min(cand.size(), static_cast<size_t>(std::max(1, opt.strip)));
    for (size_t q = 0; q < k; ++q) rows.push_back(cand[k > 1 ? q * (cand.size() - 1) / (k - 1) : 0]);
    // The frame with the worst fused heading error is the one worth seeing.
    size_t worst = r.c.n;
    double worst_err = -1;
    for (size_t i : cand) {
      const double e = std::fabs(r.c.at("heading_raw_deg", i) - j.yaw[i]);
      if (std::isfinite(e) && e > worst_err) {
        worst_err = e;
        worst = i;
      }
    }
    if (worst < r.c.n && std::find(rows.begin(), rows.end(), worst) == rows.end()) {
      if (rows.size() >= 2) rows[rows.size() / 2] = worst;
      else rows.push_back(worst);
      std::sort(rows.begin(), rows.end());
    }
  }
  std::string s = "<div class=\"key\">";
  for (const Measure& m : kMeasures) s += std::string("<span><i style=\"background:") + m.colour + "\"></i>" + m.label + "</span>";
  s += "<span><i style=\"background:#ffff00\"></i>three-line model</span><span>▼ true vanishing point</span></div>";
  s += "<div class=\"strip\">";
  for (size_t i : rows) s += frame_tile(r, j, i, frame_path(r, listing, i), notes);
  s += "</div>";
  return s;
}

std::string summary_table(const ReplayLog& r, const Joined& j, double hfov) {
  std::vector<std::vector<std::string>> rows;
  auto add = [&](const std::string& name, const std::vector<double>& est) {
    const HeadingStats h = heading_stats(est, j.yaw);
    if (h.n == 0) return;
    rows.push_back({name, std::to_string(h.n), fmt(h.mean_abs, 3), fmt(h.p95_abs, 3),
                    h.sign_n ? pct(h.sign_ok) + " of " + std::to_string(h.sign_n) : "—"});
  };
  for (const Measure& m : kMeasures) {
    std::vector<double> est(r.c.n, kNaN);
    for (size_t i = 0; i < r.c.n; ++i) {
      const double col = r.c.at(m.col, i);
      if (std::isfinite(col)) est[i] = heading_from_column(col, hfov);
    }
    add(std::string(m.label) + " (pinhole)", est);
  }
  add("fused (heading_raw_deg)", column_or_nan(r.c, "heading_raw_deg"));
  add("filtered (heading_deg)", column_or_nan(r.c, "heading_deg"));
  std::string s;
  if (!rows.empty())
    s += "<h3>Heading against truth</h3>" +
         html_table({"estimate", "frames", "mean |error| °", "p95 |error| °", "sign right, |yaw| ≥ 5°"}, rows);
  rows.clear();
  auto addd = [&](const std::string& name, const std::vector<double>& est) {
    const RelStats d = distance_stats(est, j.dist);
    if (d.n) rows.push_back({name, std::to_string(d.n), pct(d.median)});
  };
  for (const DistMeasure& m : kDist) addd(m.label, column_or_nan(r.c, m.col));
  addd("filtered (distance_m)", column_or_nan(r.c, "distance_m"));
  if (!rows.empty())
    s += "<h3>Distance to the end against truth (1.5 m ≤ true ≤ 10 m)</h3>" +
         html_table({"estimate", "frames", "median relative error"}, rows);
  rows.clear();
  const RelStats lat = abs_stats(column_or_nan(r.c, "lateral_m"), j.lateral);
  const RelStats wid = rel_stats(column_or_nan(r.c, "width_m"), j.width);
  if (lat.n) rows.push_back({"lateral position", std::to_string(lat.n), fmt(lat.median, 3) + " m"});
  if (wid.n) rows.push_back({"corridor width", std::to_string(wid.n), pct(wid.median) + " (relative)"});
  if (!rows.empty()) s += "<h3>Corridor geometry against truth</h3>" + html_table({"estimate", "frames", "median error"}, rows);
  return s;
}

}  // namespace

std::string section_replay(const ReplayLog& r, size_t index, const Options& opt, Notes& notes) {
  const std::string id = "replay" + std::to_string(index);
  const Columns& c = r.c;
  const Joined j = join_truth(r);
  const double hfov = r.hfov_deg;
  std::string s = "<section id=\"" + id + "\"><h2>Replay: " + esc(c.file) + "</h2>";
  s += "<p class=\"small\">" + std::to_string(c.n) + " frames" +
       (r.has_truth ? ", truth from " + esc(r.truth.file) : std::string(", no truth")) +
       (r.frames_dir.empty() ? std::string() : ", frames from " + esc(r.frames_dir)) + ", horizontal field of view " +
       fmt(hfov) + "° for the measures' columns.</p>";

  // Gated frames shaded in the heading and distance plots.
  std::vector<Span> gated;
  for (size_t i = 0; i < c.n; ++i) {
    const std::string g = gate_label(c, i);
    if (g == "processed") continue;
    const std::string colour = g == "invalid frame" ? "#d62728" : "#999";
    if (!gated.empty() && gated.back().colour == colour && std::fabs(gated.back().x1 - (j.frame[i] - 0.5)) < 1e-9)
      gated.back().x1 = j.frame[i] + 0.5;
    else
      gated.push_back({j.frame[i] - 0.5, j.frame[i] + 0.5, colour});
  }

  Plot h;
  h.id = id + "-heading";
  h.title = "Heading: each measure (pinhole from its column), fused and filtered" +
            std::string(r.has_truth ? " against truth" : "");
  h.xlabel = "frame";
  h.ylabel = "heading ° (+ = turned right)";
  h.height = 300;
  h.spans = gated;
  for (const Measure& m : kMeasures) {
    if (!c.has(m.col)) continue;
    Series se{m.label, m.colour, j.frame, std::vector<double>(c.n, kNaN), Series::Style::dots, 1.2, false};
    for (size_t i = 0; i < c.n; ++i) {
      const double col = c.at(m.col, i);
      if (std::isfinite(col)) se.y[i] = heading_from_column(col, hfov);
    }
    h.series.push_back(std::move(se));
  }
  if (c.has("heading_raw_deg"))
    h.series.push_back({"fused", "#d62728", j.frame, column_or_nan(c, "heading_raw_deg"), Series::Style::line, 1.2, false});
  if (c.has("heading_deg"))
    h.series.push_back({"filtered", "#000", j.frame, column_or_nan(c, "heading_deg"), Series::Style::line, 2.2, false});
  if (r.has_truth) h.series.push_back({"truth", "#e377c2", j.frame, j.yaw, Series::Style::line, 2.0, true});
  s += render_plot(h);

  Plot d;
  d.id = id + "-distance";
  d.title = "Distance to the end of the corridor: each measure and filtered" + std::string(r.has_truth ? " against truth" : "");
  d.xlabel = "frame";
  d.ylabel = "metres";
  d.spans = gated;
  for (const DistMeasure& m : kDist)
    if (c.has(m.col)) d.series.push_back({m.label, m.colour, j.frame, column_or_nan(c, m.col), Series::Style::dots, 1.2, false});
  if (c.has("distance_m"))
    d.series.push_back({"filtered", "#000", j.frame, column_or_nan(c, "distance_m"), Series::Style::line, 2.2, false});
  if (r.has_truth) d.series.push_back({"truth", "#e377c2", j.frame, j.dist, Series::Style::line, 2.0, true});
  s += render_plot(d);

  // Gate decisions.
  std::vector<Segment> segs;
  size_t counts[3] = {0, 0, 0};
  const std::vector<std::string> labels = {"processed", "gated (measures skipped)", "invalid frame"};
  for (size_t i = 0; i < c.n; ++i) {
    const std::string g = gate_label(c, i);
    counts[std::find(labels.begin(), labels.end(), g) - labels.begin()]++;
    if (!segs.empty() && segs.back().label == g && std::fabs(segs.back().t1 - (j.frame[i] - 0.5)) < 1e-6)
      segs.back().t1 = j.frame[i] + 0.5;
    else
      segs.push_back({j.frame[i] - 0.5, j.frame[i] + 0.5, g});
  }
  s += render_timeline(id + "-gate",
                       "Gate decisions: " + std::to_string(counts[0]) + " processed, " + std::to_string(counts[1]) +
                           " gated, " + std::to_string(counts[2]) + " invalid",
                       "frame", segs, {}, labels, {"#2ca02c", "#bbbbbb", "#d62728"});

  if (c.has("proc_us")) {
    Plot p;
    p.id = id + "-cpu";
    p.title = "CPU per frame (proc_us)";
    p.xlabel = "frame";
    p.ylabel = "µs";
    p.height = 220;
    Series proc{"processed", "#2ca02c", j.frame, std::vector<double>(c.n, kNaN), Series::Style::dots, 1.2, false};
    Series gate{"gated or invalid", "#7f7f7f", j.frame, std::vector<double>(c.n, kNaN), Series::Style::dots, 1.2, false};
    for (size_t i = 0; i < c.n; ++i) (gate_label(c, i) == "processed" ? proc : gate).y[i] = c.at("proc_us", i);
    p.series = {proc, gate};
    s += render_plot(p);
  }

  if (c.has("width_m") || c.has("lateral_m")) {
    Plot g;
    g.id = id + "-geometry";
    g.title = "Corridor geometry (three-line model)";
    g.xlabel = "frame";
    g.ylabel = "metres";
    g.height = 240;
    if (c.has("width_m")) g.series.push_back({"width", "#1f77b4", j.frame, column_or_nan(c, "width_m"), Series::Style::line, 1.5, false});
    if (c.has("lateral_m"))
      g.series.push_back({"lateral (+ = right)", "#ff7f0e", j.frame, column_or_nan(c, "lateral_m"), Series::Style::line, 1.5, false});
    if (r.has_truth && r.truth.has("width_m"))
      g.series.push_back({"true width", "#1f77b4", j.frame, j.width, Series::Style::line, 1.5, true});
    if (r.has_truth && r.truth.has("lateral_m"))
      g.series.push_back({"true lateral", "#ff7f0e", j.frame, j.lateral, Series::Style::line, 1.5, true});
    s += render_plot(g);
  }

  if (r.has_truth) s += summary_table(r, j, hfov);
  s += "<h3>What the robot saw (32×24, enlarged 8×)</h3>" + strip(r, j, opt, notes);
  s += "</section>";
  return s;
}

}  // namespace lrnav::report
