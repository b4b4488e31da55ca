// SPDX-License-Identifier: MIT
#include "core/omni_unwrap.h"

#include <algorithm>
#include <cmath>

namespace lrnav {

template <int W, int H>
Status omni_unwrap(const GreyView& src, const OmniMirror& m, OmniSampling s, Frame<W, H>& out) {
  if (!src.valid() || !std::isfinite(m.cx) || !std::isfinite(m.cy) || !std::isfinite(m.r_inner) ||
      !std::isfinite(m.r_outer) || !std::isfinite(m.heading_deg) || m.r_inner < 0.0f || m.r_outer <= m.r_inner) {
    return Errc::invalid_argument;
  }
  // The whole ring must lie inside the image (bilinear needs one more pixel).
  const float margin = s == OmniSampling::bilinear ? 1.0f : 0.5f;
  if (m.cx - m.r_outer < -0.5f || m.cy - m.r_outer < -0.5f ||
      m.cx + m.r_outer > static_cast<float>(src.width) - margin ||
      m.cy + m.r_outer > static_cast<float>(src.height) - margin) {
    return Errc::invalid_argument;
  }
  constexpr float kDeg = 3.14159265358979f / 180.0f;
  const float sense = m.mirrored ? -1.0f : 1.0f;
  for (int c = 0; c < W; ++c) {
    const float phi = (static_cast<float>(c) + 0.5f) * 360.0f / static_cast<float>(W) - 180.0f;
    const float a = (m.heading_deg + sense * phi) * kDeg;
    const float sx = std::sin(a), sy = -std::cos(a);
    for (int r = 0; r < H; ++r) {
      const float rho = m.r_outer - (static_cast<float>(r) + 0.5f) * (m.r_outer - m.r_inner) / static_cast<float>(H);
      const float x = m.cx + rho * sx, y = m.cy + rho * sy;
      uint8_t v = 0;
      if (s == OmniSampling::nearest) {
        const int ix = std::min(src.width - 1, std::max(0, static_cast<int>(std::lround(x))));
        const int iy = std::min(src.height - 1, std::max(0, static_cast<int>(std::lround(y))));
        v = src.at(ix, iy);
      } else {
        const int x0 = std::min(src.width - 2, std::max(0, static_cast<int>(std::floor(x))));
        const int y0 = std::min(src.height - 2, std::max(0, static_cast<int>(std::floor(y))));
        const float fx = std::min(1.0f, std::max(0.0f, x - static_cast<float>(x0)));
        const float fy = std::min(1.0f, std::max(0.0f, y - static_cast<float>(y0)));
        const float top = (1.0f - fx) * src.at(x0, y0) + fx * src.at(x0 + 1, y0);
        const float bot = (1.0f - fx) * src.at(x0, y0 + 1) + fx * src.at(x0 + 1, y0 + 1);
        v = static_cast<uint8_t>(std::lround((1.0f - fy) * top + fy * bot));
      }
      out.at(c, r) = v;
    }
  }
  return {};
}

#define LRNAV_INSTANTIATE(W, H) \
  template Status omni_unwrap<W, H>(const GreyView&, const OmniMirror&, OmniSampling, Frame<W, H>&);
LRNAV_FOR_EACH_STRIP_SIZE(LRNAV_INSTANTIATE)
#undef LRNAV_INSTANTIATE

}  // namespace lrnav
