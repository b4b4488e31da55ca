// SPDX-License-Identifier: MIT
#include "drivers/v4l2/jpeg_scale.h"

namespace lrnav::v4l2 {

Result<ScaleFactor> choose_jpeg_scale(const ScaleFactor* factors, int n, int width, int height, int min_width,
                                      int min_height) {
  if (factors == nullptr || n <= 0 || width < min_width || height < min_height || min_width <= 0 || min_height <= 0)
    return Errc::invalid_argument;
  bool found = false;
  ScaleFactor best{};
  long best_area = 0;
  for (int i = 0; i < n; ++i) {
    const ScaleFactor f = factors[i];
    if (f.num <= 0 || f.den <= 0 || f.num > f.den) continue;  // never upscale
    const int w = scaled(width, f), h = scaled(height, f);
    if (w < min_width || h < min_height) continue;
    const long area = static_cast<long>(w) * h;
    if (!found || area < best_area) {
      found = true;
      best = f;
      best_area = area;
    }
  }
  if (!found) return Errc::invalid_argument;
  return best;
}

}  // namespace lrnav::v4l2
