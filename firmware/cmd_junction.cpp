// SPDX-License-Identifier: MIT
// lrnav junction: classify a corridor junction (D, M, L, T, X) from the frames of one full
// clockwise turn or from one unwrapped omnidirectional strip (dissertation chapter 6).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/junction_classifier.h"
#include "core/strip_entropy.h"
#include "firmware/args.h"
#include "firmware/commands.h"
#include "firmware/junction_sweep.h"

namespace lrnav::fw {
namespace {

float wrap360(float a) {
  float r = std::fmod(a, 360.0f);
  if (r < 0.0f) r += 360.0f;
  return r >= 360.0f ? r - 360.0f : r;
}

void print_plain(const JunctionResult& r) {
  std::printf("%s open", junction_letter(r.type));
  for (int i = 0; i < r.n_open; ++i) std::printf(" %.1f", static_cast<double>(r.open_deg[static_cast<size_t>(i)]));
  std::printf(" confidence %.2f\n", static_cast<double>(r.confidence));
}

void print_peak(const JunctionPeak& p) {
  std::printf("{\"deg\": %.2f, \"height\": %.4f, \"prominence\": %.4f, \"mu_deg\": %.2f, \"sigma_deg\": %.2f, "
              "\"amplitude\": %.4f, \"left_valley_deg\": %.2f, \"right_valley_deg\": %.2f}",
              static_cast<double>(p.deg), static_cast<double>(p.height), static_cast<double>(p.prominence),
              static_cast<double>(p.mu_deg), static_cast<double>(p.sigma_deg), static_cast<double>(p.amplitude),
              static_cast<double>(p.left_valley_deg), static_cast<double>(p.right_valley_deg));
}

// "peaks": the accepted peaks in the order of open_deg; "rejected": the other candidates.
void print_json(const JunctionResult& r) {
  std::printf("{\"type\": \"%s\", \"open_deg\": [", junction_letter(r.type));
  for (int i = 0; i < r.n_open; ++i) {
    std::printf("%s%.1f", i ? ", " : "", static_cast<double>(r.open_deg[static_cast<size_t>(i)]));
  }
  std::printf("], \"peaks\": [");
  int printed = 0;
  for (int i = 0; i < r.n_open; ++i) {
    for (int k = 0; k < r.n_peaks; ++k) {
      const JunctionPeak& p = r.peaks[static_cast<size_t>(k)];
      if (p.accepted && std::fabs(p.deg - r.open_deg[static_cast<size_t>(i)]) < 1e-4f) {
        std::printf("%s", printed++ ? ", " : "");
        print_peak(p);
        break;
      }
    }
  }
  std::printf("], \"rejected\": [");
  printed = 0;
  for (int k = 0; k < r.n_peaks; ++k) {
    const JunctionPeak& p = r.peaks[static_cast<size_t>(k)];
    if (p.accepted) continue;
    std::printf("%s", printed++ ? ", " : "");
    print_peak(p);
  }
  std::printf("], \"confidence\": %.3f}\n", static_cast<double>(r.confidence));
}

// Adds the heading of sample 0 to every direction of the result.
void rotate_result(JunctionResult& r, float by) {
  for (int i = 0; i < r.n_open; ++i) r.open_deg[static_cast<size_t>(i)] = wrap360(r.open_deg[static_cast<size_t>(i)] + by);
  for (int i = 0; i < r.n_peaks; ++i) {
    JunctionPeak& p = r.peaks[static_cast<size_t>(i)];
    p.deg = wrap360(p.deg + by);
    p.mu_deg = wrap360(p.mu_deg + by);
    p.left_valley_deg = wrap360(p.left_valley_deg + by);
    p.right_valley_deg = wrap360(p.right_valley_deg + by);
  }
  std::sort(r.open_deg.begin(), r.open_deg.begin() + r.n_open);
}

}  // namespace

int cmd_junction(int argc, char** argv) {
  Args a("junction", "DIR --step-deg S [--start-deg A] [--json]  |  --panorama FILE [--json]");
  a.option("--step-deg", "S", "degrees between consecutive frames of the clockwise turn");
  a.option("--start-deg", "A", "heading of the first frame, added to every direction", "0");
  a.option("--panorama", "FILE", "classify one unwrapped 360-degree strip (PGM, columns = azimuth)");
  a.option("--window-deg", "W", "panorama: azimuth window whose entropy each column gets", "14");
  a.option("--pano-decimate", "N", "panorama: keep every N-th column and row of the strip", "2");
  a.option("--sigma-deg", "DEG", "Gaussian smoothing of the entropy curve", "9");
  a.option("--deriv-sigma-deg", "DEG", "width of the derivative-of-Gaussian kernel", "6");
  a.option("--min-sep-deg", "DEG", "minimum angle between two peaks (w)", "60");
  a.option("--min-prominence", "F", "fraction of the curve's range a peak must rise above its valleys", "0.5");
  a.option("--measure", "M", "per-frame entropy: opening (gradient, central band) or grey (whole frame)",
           "opening");
  a.flag("--json", "print one JSON object instead of one line");
  a.flag("--curve", "print the entropy curve as CSV (deg,entropy_bits) and exit");
  if (!a.parse(argc, argv)) return a.help_requested() ? 0 : 2;

  JunctionParams p;
  double v = 0;
  if (!a.get_double("--sigma-deg", 0, 90, v)) return 2;
  p.smooth_sigma_deg = static_cast<float>(v);
  if (!a.get_double("--deriv-sigma-deg", 0, 90, v)) return 2;
  p.deriv_sigma_deg = static_cast<float>(v);
  if (!a.get_double("--min-sep-deg", 0, 180, v)) return 2;
  p.min_separation_deg = static_cast<float>(v);
  if (!a.get_double("--min-prominence", 0, 0.99, v)) return 2;
  p.min_prominence = static_cast<float>(v);
  double start = 0;
  if (!a.get_double("--start-deg", -3600, 3600, start)) return 2;

  JunctionResult r;
  std::string err;
  const bool panorama = a.has("--panorama");
  if (panorama) {
    if (!a.positional().empty() || a.has("--step-deg")) {
      std::fprintf(stderr, "lrnav junction: --panorama FILE takes no DIR and no --step-deg\n");
      return 2;
    }
    PanoramaOptions po;
    if (!a.get_double("--window-deg", 1, 360, po.window_deg)) return 2;
    long dec = 0;
    if (!a.get_int("--pano-decimate", 1, 16, dec)) return 2;
    po.decimate = static_cast<int>(dec);
    const std::string measure = a.value("--measure");
    if (measure != "opening" && measure != "grey") {
      std::fprintf(stderr, "lrnav junction: option '--measure': '%s' is not 'opening' or 'grey'\n", measure.c_str());
      return 2;
    }
    po.measure = measure == "grey" ? StripMeasure::grey : StripMeasure::gradient;
    const std::string file = a.value("--panorama");
    if (a.has("--curve")) {
      std::vector<float> e;
      if (!panorama_entropy(file, po, e, err)) {
        std::fprintf(stderr, "lrnav junction: %s\n", err.c_str());
        return 2;
      }
      std::printf("deg,entropy_bits\n");
      for (size_t c = 0; c < e.size(); ++c) {
        std::printf("%.2f,%.4f\n",
                    static_cast<double>(strip_column_azimuth_deg(static_cast<int>(c), static_cast<int>(e.size()))),
                    static_cast<double>(e[c]));
      }
      return 0;
    }
    if (!classify_panorama(file, po, p, r, err)) {
      std::fprintf(stderr, "lrnav junction: %s\n", err.c_str());
      return 2;
    }
  } else {
    if (a.positional().size() != 1) {
      std::fprintf(stderr, "lrnav junction: expected one folder of frames (or --panorama FILE)\n");
      a.print_usage();
      return 2;
    }
    double step = 0;
    if (!a.get_double("--step-deg", 0.25, 90, step)) return 2;
    const std::string dir = a.positional()[0];
    std::vector<float> e;
    const std::string measure = a.value("--measure");
    if (measure != "opening" && measure != "grey") {
      std::fprintf(stderr, "lrnav junction: option '--measure': '%s' is not 'opening' or 'grey'\n", measure.c_str());
      return 2;
    }
    const FrameMeasure fo = measure == "grey" ? FrameMeasure::grey : FrameMeasure::opening;
    if (!sweep_entropy(dir, fo, e, err)) {
      std::fprintf(stderr, "lrnav junction: %s\n", err.c_str());
      return 2;
    }
    if (a.has("--curve")) {
      std::printf("deg,entropy_bits\n");
      for (size_t k = 0; k < e.size(); ++k) {
        std::printf("%.2f,%.4f\n", static_cast<double>(wrap360(static_cast<float>(start + step * static_cast<double>(k)))),
                    static_cast<double>(e[k]));
      }
      return 0;
    }
    if (!classify_junction(e.data(), static_cast<int>(e.size()), static_cast<float>(step), p, r)) {
      std::fprintf(stderr, "lrnav junction: %s: %s (%zu frames, %.2f degrees apart = %.1f degrees)\n", dir.c_str(),
                   junction_fault_text(r.fault), e.size(), step, step * static_cast<double>(e.size()));
      return 2;
    }
    rotate_result(r, static_cast<float>(start));
  }
  if (a.has("--json")) {
    print_json(r);
  } else {
    print_plain(r);
  }
  return 0;
}

}  // namespace lrnav::fw
