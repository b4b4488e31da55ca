// SPDX-License-Identifier: MIT
// Unwrapping a catadioptric (camera + mirror) image to a panoramic strip (dissertation
// section 6.2, Figures 6.3-6.4). The mirror appears as a ring between r_inner and r_outer
// pixels around the centre (cx, cy). Output column c looks at azimuth
//   phi_c = (c + 0.5) * 360 / W - 180 degrees from the heading (clockwise positive, so the
//   centre of the strip looks along the heading, as the shared panoramas),
// and output row r samples radius
//   rho_r = r_outer - (r + 0.5) * (r_outer - r_inner) / H      (row 0 = outer edge of the ring).
// The source point is x = cx + rho sin(heading + s*phi), y = cy - rho cos(heading + s*phi),
// where heading_deg is the image direction of the robot's heading (0 = up in the image,
// clockwise on screen) and s = +1, or -1 when mirrored (a mirror reverses the turning sense
// seen in the image). Sampling is bilinear or nearest; a point outside the image is an error,
// not a guess.
#pragma once

#include <cstdint>

#include "core/frame.h"
#include "core/status.h"

namespace lrnav {

struct OmniMirror {
  float cx = 0, cy = 0;            // ring centre, pixel coordinates (pixel i has its centre at i)
  float r_inner = 0, r_outer = 0;  // radii in pixels, 0 <= r_inner < r_outer
  float heading_deg = 0;           // image direction of the heading, clockwise from up
  bool mirrored = false;           // azimuth runs counter-clockwise in the image
};

enum class OmniSampling : uint8_t { nearest, bilinear };

// Fails (invalid_argument) when the source or mirror is invalid or the ring leaves the image.
template <int W, int H>
Status omni_unwrap(const GreyView& src, const OmniMirror& m, OmniSampling s, Frame<W, H>& out);

// The strip sizes the unwrapper is instantiated for: 360x60 (the shared panoramas),
// 180x30 and 164x24 (the dissertation's down-sampled omnidirectional images).
#define LRNAV_FOR_EACH_STRIP_SIZE(M) M(360, 60) M(180, 30) M(164, 24)

}  // namespace lrnav
