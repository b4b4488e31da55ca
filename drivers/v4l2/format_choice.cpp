// SPDX-License-Identifier: MIT
#include "drivers/v4l2/format_choice.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace lrnav::v4l2 {

namespace {

uint32_t clamp_step(uint32_t want, uint32_t lo, uint32_t hi, uint32_t step) {
  if (want < lo) want = lo;
  if (want > hi) want = hi;
  if (step > 1) want = lo + (want - lo) / step * step;
  return want;
}

int64_t size_cost(uint32_t w, uint32_t h, const FormatRequest& req) {
  return std::llabs(static_cast<int64_t>(w) - req.width) + std::llabs(static_cast<int64_t>(h) - req.height);
}

}  // namespace

Fraction choose_interval(const DeviceOffer& offer, const SizeOffer& size, double fps) {
  Fraction best{};
  if (fps <= 0.0) return best;
  double best_err = 1e300;
  for (uint16_t i = 0; i < size.n_intervals; ++i) {
    const Fraction f = offer.intervals[size.first_interval + i];
    if (f.num == 0 || f.den == 0) continue;
    const double err = std::fabs(static_cast<double>(f.den) / f.num - fps);
    if (err < best_err) {
      best_err = err;
      best = f;
    }
  }
  return best;
}

Result<FormatChoice> choose_format(const DeviceOffer& offer, const FormatRequest& req) {
  if (req.n_formats <= 0 || req.n_formats > kMaxPreferences || req.width < req.min_width ||
      req.height < req.min_height || !(req.fps >= 0.0))
    return Errc::invalid_argument;
  for (int p = 0; p < req.n_formats; ++p) {
    const FormatOffer* f = offer.find(req.formats[static_cast<size_t>(p)]);
    if (f == nullptr) continue;
    if (f->n_sizes == 0) {
      // The device does not enumerate sizes: ask for the preferred size; S_FMT adjusts it.
      return FormatChoice{f->fourcc, req.width, req.height, {}};
    }
    int64_t best_cost = INT64_MAX;
    FormatChoice best{};
    const SizeOffer* best_size = nullptr;
    for (uint16_t k = 0; k < f->n_sizes; ++k) {
      const SizeOffer& s = offer.sizes[f->first_size + k];
      uint32_t w = s.width, h = s.height;
      if (s.stepwise) {
        if (s.max_width < req.min_width || s.max_height < req.min_height) continue;
        w = clamp_step(req.width, s.width, s.max_width, s.step_width);
        h = clamp_step(req.height, s.height, s.max_height, s.step_height);
        if (w < req.min_width || h < req.min_height) continue;
      }
      if (w < req.min_width || h < req.min_height) continue;
      const int64_t cost = size_cost(w, h, req);
      // Ties go to the smaller image: fewer bytes to touch.
      if (cost < best_cost || (cost == best_cost && static_cast<uint64_t>(w) * h < static_cast<uint64_t>(best.width) * best.height)) {
        best_cost = cost;
        best = FormatChoice{f->fourcc, w, h, {}};
        best_size = &s;
      }
    }
    if (best_size != nullptr) {
      best.interval = choose_interval(offer, *best_size, req.fps);
      return best;
    }
  }
  return Errc::not_supported;
}

void describe_preferences(const FormatRequest& req, char* buf, int size) {
  if (size <= 0) return;
  buf[0] = '\0';
  int len = 0;
  for (int p = 0; p < req.n_formats && p < kMaxPreferences && len < size; ++p) {
    const int n = std::snprintf(buf + len, static_cast<size_t>(size - len), "%s%s", p ? "," : "",
                                fourcc_name(req.formats[static_cast<size_t>(p)]).s);
    if (n < 0) return;
    len += n;
  }
}

}  // namespace lrnav::v4l2
