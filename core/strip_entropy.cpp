// SPDX-License-Identifier: MIT
#include "core/strip_entropy.h"

#include <cmath>

#include "core/histogram.h"

namespace lrnav {
namespace {

// The histogram value of column c, row y.
uint8_t sample(const GreyView& s, StripMeasure m, int c, int y) {
  if (m == StripMeasure::grey) return s.at(c, y);
  const int v = s.at(c, y);
  const int dx = s.at((c + 1) % s.width, y) - v;
  const int dy = s.at(c, y + 1) - v;
  const int g = (dx < 0 ? -dx : dx) + (dy < 0 ? -dy : dy);
  return static_cast<uint8_t>(g >= 64 ? 255 : 4 * g);
}

template <int Bins>
void slide(const GreyView& s, StripMeasure m, int rows, int window_cols, float* out) {
  const int w = s.width;
  Histogram<Bins> h;
  const int left = window_cols / 2;
  for (int k = -left; k < window_cols - left; ++k) {
    const int c = ((k % w) + w) % w;
    for (int y = 0; y < rows; ++y) h.add(sample(s, m, c, y));
  }
  for (int c = 0; c < w; ++c) {
    out[c] = entropy_bits(h);
    const int leaving = ((c - left) % w + w) % w;
    const int entering = (c - left + window_cols) % w;
    for (int y = 0; y < rows; ++y) {
      h.remove(sample(s, m, leaving, y));
      h.add(sample(s, m, entering, y));
    }
  }
}

}  // namespace

Status strip_column_entropy(const GreyView& strip, int window_cols, StripMeasure m, float* out, int max_out) {
  if (!strip.valid() || out == nullptr || strip.width < 12 || strip.width > kMaxStripColumns || strip.height < 3 ||
      max_out < strip.width || window_cols < 1 || window_cols > strip.width ||
      static_cast<long>(window_cols) * strip.height > 65535) {
    return Errc::invalid_argument;
  }
  if (m == StripMeasure::grey) {
    slide<256>(strip, m, strip.height, window_cols, out);
  } else {
    slide<16>(strip, m, (2 * strip.height) / 3, window_cols, out);
  }
  return {};
}

float strip_column_azimuth_deg(int c, int width) {
  const float a = (static_cast<float>(c) + 0.5f) * 360.0f / static_cast<float>(width) - 180.0f;
  float r = std::fmod(a, 360.0f);
  if (r < 0.0f) r += 360.0f;
  return r >= 360.0f ? r - 360.0f : r;
}

}  // namespace lrnav
