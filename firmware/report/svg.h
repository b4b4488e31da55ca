// SPDX-License-Identifier: MIT
// Inline SVG plots for the report, drawn here (no script, no library): x/y line plots with
// gaps at NaN, shaded spans and vertical markers; a category timeline (states, gate
// decisions); horizontal bars (CPU per task); a top-down map (corridors and a trajectory).
// Every plot is one <svg class="plot"> with a fixed width and height in user units, so a
// browser lays it out without any script.
#pragma once

#include <string>
#include <vector>

namespace lrnav::report {

std::string xml_escape(const std::string& s);
// Compact number for labels and attributes: up to `digits` significant digits.
std::string fmt(double v, int digits = 4);

// "Nice" tick positions covering [lo, hi], about `target` of them.
std::vector<double> nice_ticks(double lo, double hi, int target);

struct Series {
  enum class Style { line, dots, step };
  std::string label, colour;
  std::vector<double> x, y;  // NaN in y (or x) breaks the line
  Style style = Style::line;
  double width = 1.5;
  bool dashed = false;
};

struct Span {
  double x0 = 0, x1 = 0;
  std::string colour;
};

struct VLine {
  double x = 0;
  std::string colour, title;
};

struct Plot {
  std::string id, title, xlabel, ylabel;
  int width = 960, height = 260;
  bool fixed_y = false;
  double y0 = 0, y1 = 1;
  std::vector<Series> series;
  std::vector<Span> spans;
  std::vector<VLine> vlines;
};

std::string render_plot(const Plot& p);

struct Segment {
  double t0 = 0, t1 = 0;
  std::string label;
};
struct Mark {
  double t = 0;
  std::string title;
};
// Coloured bands over time, one colour per distinct label (or from `colours`, parallel to
// `labels`), with tick marks whose <title> tells what happened.
std::string render_timeline(const std::string& id, const std::string& title, const std::string& xlabel,
                            const std::vector<Segment>& segs, const std::vector<Mark>& marks,
                            const std::vector<std::string>& labels = {}, const std::vector<std::string>& colours = {},
                            int width = 960);

struct Bar {
  std::string label;
  double mean = 0, max = 0;  // max < 0: not known
};
std::string render_bars(const std::string& id, const std::string& title, const std::string& unit,
                        const std::vector<Bar>& bars, int width = 960);

struct Rect {
  double x0 = 0, z0 = 0, x1 = 0, z1 = 0;
};
struct MapMark {
  enum class Kind { collision, turn, transition, start };
  double x = 0, z = 0;
  Kind kind = Kind::transition;
  std::string title;
};
// Top-down view, +x to the right and +z up, equal scale on both axes.
std::string render_map(const std::string& id, const std::string& title, const std::vector<Rect>& corridors,
                       const std::vector<double>& x, const std::vector<double>& z, const std::vector<MapMark>& marks,
                       int width = 960, int height = 640);

// The palette used for series and states.
const std::string& palette(size_t i);

}  // namespace lrnav::report
