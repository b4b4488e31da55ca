// SPDX-License-Identifier: MIT
#include "firmware/report/svg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

namespace lrnav::report {
namespace {

constexpr int kLeft = 64, kRight = 16, kTop = 40, kBottom = 38;

struct Axis {
  double lo = 0, hi = 1;
  double px0 = 0, px1 = 1;  // pixel positions of lo and hi
  double map(double v) const { return px0 + (v - lo) / (hi - lo) * (px1 - px0); }
};

void widen(double& lo, double& hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) {
    lo = 0;
    hi = 1;
  }
  if (hi - lo < 1e-9) {
    const double m = std::max(1e-3, std::fabs(lo) * 0.05);
    lo -= m;
    hi += m;
  }
}

std::string text_el(double x, double y, const std::string& s, const char* anchor = "start", const char* extra = "") {
  return "<text x=\"" + fmt(x) + "\" y=\"" + fmt(y) + "\" text-anchor=\"" + anchor + "\"" + extra + ">" +
         xml_escape(s) + "</text>";
}

std::string svg_open(const std::string& id, int w, int h) {
  return "<svg class=\"plot\" id=\"" + xml_escape(id) + "\" xmlns=\"http://www.w3.org/2000/svg\" width=\"" +
         std::to_string(w) + "\" height=\"" + std::to_string(h) + "\" viewBox=\"0 0 " + std::to_string(w) + " " +
         std::to_string(h) + "\" font-family=\"sans-serif\" font-size=\"11\">";
}

// Axes frame, ticks, grid and labels.
std::string axes(const Axis& ax, const Axis& ay, const std::string& xlabel, const std::string& ylabel, int w, int h) {
  std::string s;
  s += "<rect x=\"" + fmt(ax.px0) + "\" y=\"" + fmt(ay.px1) + "\" width=\"" + fmt(ax.px1 - ax.px0) + "\" height=\"" +
       fmt(ay.px0 - ay.px1) + "\" fill=\"#fff\" stroke=\"#888\"/>";
  for (double t : nice_ticks(ax.lo, ax.hi, 8)) {
    const double x = ax.map(t);
    s += "<line x1=\"" + fmt(x) + "\" y1=\"" + fmt(ay.px1) + "\" x2=\"" + fmt(x) + "\" y2=\"" + fmt(ay.px0) +
         "\" stroke=\"#eee\"/>";
    s += text_el(x, ay.px0 + 14, fmt(t), "middle");
  }
  for (double t : nice_ticks(ay.lo, ay.hi, 5)) {
    const double y = ay.map(t);
    s += "<line x1=\"" + fmt(ax.px0) + "\" y1=\"" + fmt(y) + "\" x2=\"" + fmt(ax.px1) + "\" y2=\"" + fmt(y) +
         "\" stroke=\"" + (std::fabs(t) < 1e-12 ? "#bbb" : "#eee") + "\"/>";
    s += text_el(ax.px0 - 4, y + 4, fmt(t), "end");
  }
  s += text_el((ax.px0 + ax.px1) / 2, h - 6, xlabel, "middle");
  s += "<text transform=\"translate(12," + fmt((ay.px0 + ay.px1) / 2) + ") rotate(-90)\" text-anchor=\"middle\">" +
       xml_escape(ylabel) + "</text>";
  (void)w;
  return s;
}

// Keeps at most about 2 points per pixel column: the first, min, max and last of each
// column, in order, so spikes survive.
void thin(const std::vector<double>& x, const std::vector<double>& y, const Axis& ax, std::vector<double>& ox,
          std::vector<double>& oy) {
  const size_t n = std::min(x.size(), y.size());
  const double cols = std::fabs(ax.px1 - ax.px0);
  if (static_cast<double>(n) <= 3 * cols) {
    ox.assign(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(n));
    oy.assign(y.begin(), y.begin() + static_cast<std::ptrdiff_t>(n));
    return;
  }
  long cur = std::numeric_limits<long>::min();
  size_t first = 0, imin = 0, imax = 0, last = 0;
  bool open = false;
  auto flush = [&] {
    if (!open) return;
    size_t idx[4] = {first, imin, imax, last};
    std::sort(idx, idx + 4);
    size_t prev = static_cast<size_t>(-1);
    for (size_t i : idx)
      if (i != prev) {
        ox.push_back(x[i]);
        oy.push_back(y[i]);
        prev = i;
      }
    open = false;
  };
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) {
      flush();
      ox.push_back(x[i]);
      oy.push_back(std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    const long c = std::lround(ax.map(x[i]));
    if (!open || c != cur) {
      flush();
      cur = c;
      first = imin = imax = last = i;
      open = true;
    } else {
      last = i;
      if (y[i] < y[imin]) imin = i;
      if (y[i] > y[imax]) imax = i;
    }
  }
  flush();
}

}  // namespace

const std::string& palette(size_t i) {
  static const std::string kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b",
                                         "#e377c2", "#7f7f7f", "#bcbd22", "#17becf", "#393b79", "#637939"};
  return kColours[i % (sizeof kColours / sizeof kColours[0])];
}

std::string xml_escape(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&#39;"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t') o += ' ';
        else o += c;
    }
  }
  return o;
}

std::string fmt(double v, int digits) {
  if (!std::isfinite(v)) return "nan";
  if (std::fabs(v) < 1e-12) v = 0;
  char b[32];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> t;
  if (!std::isfinite(lo) || !std::isfinite(hi) || hi <= lo || target < 1) return t;
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  const double start = std::ceil(lo / step - 1e-9) * step;
  for (int i = 0; i < 100; ++i) {
    const double v = start + i * step;
    if (v > hi + step * 1e-9) break;
    t.push_back(std::fabs(v) < step * 1e-9 ? 0.0 : v);
  }
  return t;
}

std::string render_plot(const Plot& p) {
  double xlo = std::numeric_limits<double>::infinity(), xhi = -xlo, ylo = xlo, yhi = -xlo;
  for (const Series& s : p.series) {
    const size_t n = std::min(s.x.size(), s.y.size());
    for (size_t i = 0; i < n; ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      xlo = std::min(xlo, s.x[i]);
      xhi = std::max(xhi, s.x[i]);
      ylo = std::min(ylo, s.y[i]);
      yhi = std::max(yhi, s.y[i]);
    }
  }
  for (const Span& s : p.spans) {
    xlo = std::min(xlo, s.x0);
    xhi = std::max(xhi, s.x1);
  }
  if (p.fixed_y) {
    ylo = p.y0;
    yhi = p.y1;
  } else if (std::isfinite(ylo)) {
    const double m = (yhi - ylo) * 0.05;
    ylo -= m;
    yhi += m;
  }
  widen(xlo, xhi);
  widen(ylo, yhi);
  Axis ax{xlo, xhi, static_cast<double>(kLeft), static_cast<double>(p.width - kRight)};
  Axis ay{ylo, yhi, static_cast<double>(p.height - kBottom), static_cast<double>(kTop)};
  std::string s = svg_open(p.id, p.width, p.height);
  s += "<title>" + xml_escape(p.title) + "</title>";
  s += text_el(kLeft, 16, p.title, "start", " font-weight=\"bold\" font-size=\"13\"");
  s += axes(ax, ay, p.xlabel, p.ylabel, p.width, p.height);
  for (const Span& sp : p.spans) {
    const double a = ax.map(sp.x0), b = ax.map(sp.x1);
    s += "<rect x=\"" + fmt(a) + "\" y=\"" + fmt(ay.px1) + "\" width=\"" + fmt(std::max(0.5, b - a)) + "\" height=\"" +
         fmt(ay.px0 - ay.px1) + "\" fill=\"" + sp.colour + "\" opacity=\"0.15\"/>";
  }
  s += "<g clip-path=\"none\">";
  for (const Series& se : p.series) {
    std::vector<double> x, y;
    thin(se.x, se.y, ax, x, y);
    if (se.style == Series::Style::dots) {
      std::string d;
      for (size_t i = 0; i < x.size(); ++i) {
        if (!std::isfinite(x[i]) || !std::isfinite(y[i])) continue;
        d += "M" + fmt(ax.map(x[i]), 6) + " " + fmt(ay.map(y[i]), 6) + "h0.01";
      }
      if (!d.empty())
        s += "<path d=\"" + d + "\" stroke=\"" + se.colour + "\" stroke-width=\"" + fmt(se.width * 2.2) +
             "\" stroke-linecap=\"round\" fill=\"none\"><title>" + xml_escape(se.label) + "</title></path>";
      continue;
    }
    std::string d;
    bool pen = false;
    double prev_y = 0;
    for (size_t i = 0; i < x.size(); ++i) {
      if (!std::isfinite(x[i]) || !std::isfinite(y[i])) {
        pen = false;
        continue;
      }
      const double px = ax.map(x[i]), py = ay.map(y[i]);
      if (!pen) {
        d += "M" + fmt(px, 6) + " " + fmt(py, 6);
      } else {
        if (se.style == Series::Style::step) d += "H" + fmt(px, 6);
        d += "L" + fmt(px, 6) + " " + fmt(py, 6);
      }
      (void)prev_y;
      prev_y = py;
      pen = true;
    }
    if (!d.empty())
      s += "<path d=\"" + d + "\" stroke=\"" + se.colour + "\" stroke-width=\"" + fmt(se.width) + "\" fill=\"none\"" +
           (se.dashed ? " stroke-dasharray=\"5 3\"" : "") + "><title>" + xml_escape(se.label) + "</title></path>";
  }
  s += "</g>";
  for (const VLine& v : p.vlines) {
    const double x = ax.map(v.x);
    s += "<line x1=\"" + fmt(x) + "\" y1=\"" + fmt(ay.px1) + "\" x2=\"" + fmt(x) + "\" y2=\"" + fmt(ay.px0) +
         "\" stroke=\"" + v.colour + "\" stroke-dasharray=\"2 2\"><title>" + xml_escape(v.title) + "</title></line>";
  }
  // Legend along the top, right-aligned.
  double lx = p.width - kRight;
  for (size_t i = p.series.size(); i-- > 0;) {
    const Series& se = p.series[i];
    if (se.label.empty()) continue;
    const double tw = 6.2 * static_cast<double>(se.label.size()) + 30;
    lx -= tw;
    s += "<line x1=\"" + fmt(lx) + "\" y1=\"29\" x2=\"" + fmt(lx + 16) + "\" y2=\"29\" stroke=\"" + se.colour +
         "\" stroke-width=\"" + (se.style == Series::Style::dots ? "4" : "2") + "\"" +
         (se.dashed ? " stroke-dasharray=\"5 3\"" : "") + "/>";
    s += text_el(lx + 20, 33, se.label);
  }
  s += "</svg>";
  return s;
}

std::string render_timeline(const std::string& id, const std::string& title, const std::string& xlabel,
                            const std::vector<Segment>& segs, const std::vector<Mark>& marks,
                            const std::vector<std::string>& labels, const std::vector<std::string>& colours,
                            int width) {
  std::vector<std::string> order = labels;
  for (const Segment& g : segs)
    if (std::find(order.begin(), order.end(), g.label) == order.end()) order.push_back(g.label);
  auto colour_of = [&](const std::string& l) {
    const auto it = std::find(order.begin(), order.end(), l);
    const size_t i = static_cast<size_t>(it - order.begin());
    return i < colours.size() ? colours[i] : palette(i);
  };
  const int band_y = 26, band_h = 28;
  const int legend_rows = static_cast<int>((order.size() + 5) / 6);
  const int height = band_y + band_h + 34 + 16 * legend_rows;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Segment& g : segs) {
    lo = std::min(lo, g.t0);
    hi = std::max(hi, g.t1);
  }
  widen(lo, hi);
  Axis ax{lo, hi, static_cast<double>(kLeft), static_cast<double>(width - kRight)};
  // More bands than pixels: each pixel column is a stacked bar of the share of its time
  // under each label, so a gate that skips one frame in four still shows as a quarter.
  std::string s = svg_open(id, width, height);
  s += "<title>" + xml_escape(title) + "</title>";
  s += text_el(kLeft, 16, title, "start", " font-weight=\"bold\" font-size=\"13\"");
  const int cols = width - kLeft - kRight;
  if (segs.size() > static_cast<size_t>(2 * cols)) {
    s += text_el(width - kRight, 16, "(" + std::to_string(segs.size()) + " spans: each pixel column shows their shares)",
                 "end", " fill=\"#555\"");
    std::vector<std::vector<double>> cover(static_cast<size_t>(cols), std::vector<double>(order.size(), 0.0));
    const double per = (hi - lo) / cols;
    for (const Segment& g : segs) {
      const size_t li = static_cast<size_t>(std::find(order.begin(), order.end(), g.label) - order.begin());
      const int c0 = std::clamp(static_cast<int>((g.t0 - lo) / per), 0, cols - 1);
      const int c1 = std::clamp(static_cast<int>((g.t1 - lo) / per), 0, cols - 1);
      for (int c = c0; c <= c1; ++c) {
        const double a0 = std::max(g.t0, lo + c * per), b0 = std::min(g.t1, lo + (c + 1) * per);
        if (b0 > a0) cover[static_cast<size_t>(c)][li] += b0 - a0;
      }
    }
    // Heights in whole pixels; runs of equal columns become one rect per label.
    std::vector<std::vector<int>> hpx(static_cast<size_t>(cols), std::vector<int>(order.size(), 0));
    for (size_t c = 0; c < hpx.size(); ++c) {
      double tot = 0;
      for (double v : cover[c]) tot += v;
      if (tot <= 0) continue;
      int used = 0;
      for (size_t l = 0; l < order.size(); ++l) {
        hpx[c][l] = static_cast<int>(std::lround(band_h * cover[c][l] / tot));
        used += hpx[c][l];
      }
      if (used != band_h) {  // rounding: give the difference to the largest share
        const size_t big = static_cast<size_t>(std::max_element(cover[c].begin(), cover[c].end()) - cover[c].begin());
        hpx[c][big] += band_h - used;
      }
    }
    for (size_t c = 0; c < hpx.size();) {
      size_t e = c + 1;
      while (e < hpx.size() && hpx[e] == hpx[c]) ++e;
      int y = band_y;
      for (size_t l = 0; l < order.size(); ++l) {
        if (hpx[c][l] <= 0) continue;
        s += "<rect x=\"" + std::to_string(kLeft + static_cast<int>(c)) + "\" y=\"" + std::to_string(y) +
             "\" width=\"" + std::to_string(e - c) + "\" height=\"" + std::to_string(hpx[c][l]) + "\" fill=\"" +
             colour_of(order[l]) + "\"/>";
        y += hpx[c][l];
      }
      c = e;
    }
  } else {
    for (const Segment& g : segs) {
      const double a0 = ax.map(g.t0), b0 = ax.map(g.t1);
      s += "<rect x=\"" + fmt(a0, 6) + "\" y=\"" + std::to_string(band_y) + "\" width=\"" +
           fmt(std::max(0.6, b0 - a0), 6) + "\" height=\"" + std::to_string(band_h) + "\" fill=\"" + colour_of(g.label) +
           "\"><title>" + xml_escape(g.label + " " + fmt(g.t0) + "–" + fmt(g.t1)) + "</title></rect>";
    }
  }
  for (const Mark& m : marks) {
    const double x = ax.map(m.t);
    s += "<line x1=\"" + fmt(x, 6) + "\" y1=\"" + std::to_string(band_y - 4) + "\" x2=\"" + fmt(x, 6) + "\" y2=\"" +
         std::to_string(band_y + band_h + 4) + "\" stroke=\"#000\" stroke-width=\"1\"><title>" + xml_escape(m.title) +
         "</title></line>";
  }
  const double axis_y = band_y + band_h + 4;
  for (double t : nice_ticks(lo, hi, 8)) s += text_el(ax.map(t), axis_y + 12, fmt(t), "middle");
  s += text_el(width - kRight, axis_y + 12, xlabel, "end", " fill=\"#555\"");
  for (size_t i = 0; i < order.size(); ++i) {
    const double x = kLeft + static_cast<double>(i % 6) * 150;
    const double y = axis_y + 30 + 16 * static_cast<double>(i / 6);
    s += "<rect x=\"" + fmt(x) + "\" y=\"" + fmt(y - 9) + "\" width=\"12\" height=\"10\" fill=\"" + colour_of(order[i]) +
         "\"/>";
    s += text_el(x + 16, y, order[i]);
  }
  s += "</svg>";
  return s;
}

std::string render_bars(const std::string& id, const std::string& title, const std::string& unit,
                        const std::vector<Bar>& bars, int width) {
  const int row_h = 22, label_w = 150;
  const int height = 44 + row_h * static_cast<int>(bars.size()) + 24;
  double hi = 0;
  for (const Bar& b : bars) hi = std::max({hi, b.mean, b.max});
  if (hi <= 0) hi = 1;
  const std::vector<double> ticks = nice_ticks(0, hi, 6);
  if (!ticks.empty()) hi = std::max(hi, ticks.back());
  Axis ax{0, hi, static_cast<double>(label_w), static_cast<double>(width - 90)};
  std::string s = svg_open(id, width, height);
  s += "<title>" + xml_escape(title) + "</title>";
  s += text_el(kLeft, 16, title, "start", " font-weight=\"bold\" font-size=\"13\"");
  s += "<rect x=\"" + fmt(ax.px0 + 220) + "\" y=\"24\" width=\"12\" height=\"8\" fill=\"#1f77b4\"/>" +
       text_el(ax.px0 + 236, 32, "mean") + "<rect x=\"" + fmt(ax.px0 + 290) +
       "\" y=\"24\" width=\"12\" height=\"8\" fill=\"#aec7e8\"/>" + text_el(ax.px0 + 306, 32, "max");
  const int y0 = 40;
  for (double t : ticks) {
    const double x = ax.map(t);
    s += "<line x1=\"" + fmt(x) + "\" y1=\"" + std::to_string(y0) + "\" x2=\"" + fmt(x) + "\" y2=\"" +
         std::to_string(y0 + row_h * static_cast<int>(bars.size())) + "\" stroke=\"#eee\"/>";
    s += text_el(x, y0 + row_h * static_cast<int>(bars.size()) + 14, fmt(t), "middle");
  }
  for (size_t i = 0; i < bars.size(); ++i) {
    const Bar& b = bars[i];
    const double y = y0 + row_h * static_cast<double>(i);
    s += text_el(label_w - 6, y + 15, b.label, "end");
    if (b.max >= 0)
      s += "<rect x=\"" + fmt(ax.px0) + "\" y=\"" + fmt(y + 3) + "\" width=\"" + fmt(ax.map(b.max) - ax.px0) +
           "\" height=\"16\" fill=\"#aec7e8\"><title>" + xml_escape(b.label + " max " + fmt(b.max) + " " + unit) +
           "</title></rect>";
    s += "<rect x=\"" + fmt(ax.px0) + "\" y=\"" + fmt(y + 6) + "\" width=\"" + fmt(std::max(0.5, ax.map(b.mean) - ax.px0)) +
         "\" height=\"10\" fill=\"#1f77b4\"><title>" + xml_escape(b.label + " mean " + fmt(b.mean) + " " + unit) +
         "</title></rect>";
    s += text_el(ax.map(std::max(b.mean, b.max)) + 4, y + 15,
                 fmt(b.mean, 3) + (b.max >= 0 ? " / " + fmt(b.max, 3) : "") + " " + unit);
  }
  s += "</svg>";
  return s;
}

std::string render_map(const std::string& id, const std::string& title, const std::vector<Rect>& corridors,
                       const std::vector<double>& x, const std::vector<double>& z, const std::vector<MapMark>& marks,
                       int width, int height) {
  double xlo = std::numeric_limits<double>::infinity(), xhi = -xlo, zlo = xlo, zhi = -xlo;
  auto grow = [&](double a, double b) {
    if (!std::isfinite(a) || !std::isfinite(b)) return;
    xlo = std::min(xlo, a);
    xhi = std::max(xhi, a);
    zlo = std::min(zlo, b);
    zhi = std::max(zhi, b);
  };
  for (const Rect& r : corridors) {
    grow(r.x0, r.z0);
    grow(r.x1, r.z1);
  }
  for (size_t i = 0; i < std::min(x.size(), z.size()); ++i) grow(x[i], z[i]);
  widen(xlo, xhi);
  widen(zlo, zhi);
  // A straight path would give a sliver: keep the view at least a third as wide as tall.
  const double span = std::max(xhi - xlo, zhi - zlo);
  if (xhi - xlo < span / 3) {
    const double c = (xlo + xhi) / 2;
    xlo = c - span / 6;
    xhi = c + span / 6;
  }
  if (zhi - zlo < span / 3) {
    const double c = (zlo + zhi) / 2;
    zlo = c - span / 6;
    zhi = c + span / 6;
  }
  const double pad = 0.04 * std::max(xhi - xlo, zhi - zlo);
  xlo -= pad;
  xhi += pad;
  zlo -= pad;
  zhi += pad;
  const double avail_w = width - 2.0 * 20, avail_h = height - 40.0 - 28;
  const double scale = std::min(avail_w / (xhi - xlo), avail_h / (zhi - zlo));
  const double ox = 20 + (avail_w - scale * (xhi - xlo)) / 2, oy = 40 + (avail_h - scale * (zhi - zlo)) / 2;
  auto mx = [&](double v) { return ox + (v - xlo) * scale; };
  auto mz = [&](double v) { return oy + (zhi - v) * scale; };
  std::string s = svg_open(id, width, height);
  s += "<title>" + xml_escape(title) + "</title>";
  s += text_el(20, 16, title, "start", " font-weight=\"bold\" font-size=\"13\"");
  s += "<rect x=\"" + fmt(mx(xlo)) + "\" y=\"" + fmt(mz(zhi)) + "\" width=\"" + fmt(scale * (xhi - xlo)) +
       "\" height=\"" + fmt(scale * (zhi - zlo)) + "\" fill=\"" + (corridors.empty() ? "#fff" : "#555") +
       "\" stroke=\"#888\"/>";
  for (const Rect& r : corridors) {
    const double a = std::min(r.x0, r.x1), b = std::max(r.x0, r.x1), c = std::min(r.z0, r.z1), d = std::max(r.z0, r.z1);
    s += "<rect x=\"" + fmt(mx(a), 6) + "\" y=\"" + fmt(mz(d), 6) + "\" width=\"" + fmt((b - a) * scale, 6) +
         "\" height=\"" + fmt((d - c) * scale, 6) + "\" fill=\"#f4f1e8\"/>";
  }
  // Scale bar: a round number of metres about a fifth of the width.
  const std::vector<double> t = nice_ticks(0, (xhi - xlo) / 5, 1);
  const double bar = t.size() > 1 ? t[1] : 1.0;
  s += "<line x1=\"" + fmt(mx(xlo) + 8) + "\" y1=\"" + fmt(mz(zlo) - 8) + "\" x2=\"" + fmt(mx(xlo) + 8 + bar * scale) +
       "\" y2=\"" + fmt(mz(zlo) - 8) + "\" stroke=\"" + (corridors.empty() ? "#000" : "#ff0") +
       "\" stroke-width=\"3\"/>" +
       text_el(mx(xlo) + 8, mz(zlo) - 14, fmt(bar) + " m", "start", corridors.empty() ? "" : " fill=\"#ff0\"");
  // Points closer than half a pixel to the last one drawn add nothing: a 30-minute log
  // of 54 000 ticks becomes a few thousand path points without changing its shape.
  std::string d;
  bool pen = false;
  double last_x = 0, last_z = 0;
  const size_t n = std::min(x.size(), z.size());
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(z[i])) {
      pen = false;
      continue;
    }
    const double px = mx(x[i]), pz = mz(z[i]);
    const bool last_point = i + 1 == n;
    if (pen && !last_point && std::hypot(px - last_x, pz - last_z) < 0.5) continue;
    d += (pen ? "L" : "M") + fmt(px, 6) + " " + fmt(pz, 6);
    last_x = px;
    last_z = pz;
    pen = true;
  }
  if (!d.empty())
    s += "<path d=\"" + d + "\" stroke=\"#1f77b4\" stroke-width=\"1.5\" fill=\"none\"><title>trajectory</title></path>";
  for (const MapMark& m : marks) {
    const double a = mx(m.x), b = mz(m.z);
    const std::string tt = "<title>" + xml_escape(m.title) + "</title>";
    switch (m.kind) {
      case MapMark::Kind::collision:
        s += "<path d=\"M" + fmt(a - 5) + " " + fmt(b - 5) + "l10 10M" + fmt(a - 5) + " " + fmt(b + 5) +
             "l10 -10\" stroke=\"#d62728\" stroke-width=\"3\">" + tt + "</path>";
        break;
      case MapMark::Kind::turn:
        s += "<path d=\"M" + fmt(a) + " " + fmt(b - 6) + "l5 9h-10z\" fill=\"#ff7f0e\" stroke=\"#000\" stroke-width=\"0.5\">" +
             tt + "</path>";
        break;
      case MapMark::Kind::transition:
        s += "<circle cx=\"" + fmt(a) + "\" cy=\"" + fmt(b) + "\" r=\"2.5\" fill=\"#9467bd\">" + tt + "</circle>";
        break;
      case MapMark::Kind::start:
        s += "<circle cx=\"" + fmt(a) + "\" cy=\"" + fmt(b) + "\" r=\"5\" fill=\"#2ca02c\" stroke=\"#000\">" + tt +
             "</circle>";
        break;
    }
  }
  const double ly = height - 8.0;
  s += "<circle cx=\"26\" cy=\"" + fmt(ly - 4) + "\" r=\"5\" fill=\"#2ca02c\"/>" + text_el(36, ly, "start") +
       "<path d=\"M90 " + fmt(ly - 10) + "l5 9h-10z\" fill=\"#ff7f0e\"/>" + text_el(100, ly, "turn") +
       "<circle cx=\"150\" cy=\"" + fmt(ly - 4) + "\" r=\"2.5\" fill=\"#9467bd\"/>" +
       text_el(158, ly, "other state change") + "<path d=\"M280 " + fmt(ly - 9) + "l8 8M280 " + fmt(ly - 1) +
       "l8 -8\" stroke=\"#d62728\" stroke-width=\"3\"/>" + text_el(294, ly, "collision") +
       text_el(380, ly, "+x right of the start heading, +z the start heading (up)", "start", " fill=\"#555\"");
  s += "</svg>";
  return s;
}

}  // namespace lrnav::report
