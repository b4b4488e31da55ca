// SPDX-License-Identifier: MIT
// Column entropy of a panoramic strip (dissertation section 6.2, Figure 6.3c): the strip's
// columns are azimuths; the entropy (bits) of a window of window_cols columns centred on each
// column, taken round the circle, is the panoramic counterpart of the per-frame entropy of a
// rotation, and feeds classify_junction with step = 360 / width degrees.
//  - grey: 256-bin grey-level entropy of the window, all rows;
//  - gradient: as core/opening_entropy.h, the 16-bin entropy of g = |dx| + |dy| (forward
//    differences, dx taken round the circle) over rows 0 .. 2H/3 (the band above the floor
//    of a level strip). As the paper's Figure 6.3, entropy of the gradient magnitude image.
#pragma once

#include <cstdint>

#include "core/frame.h"
#include "core/status.h"

namespace lrnav {

inline constexpr int kMaxStripColumns = 1440;

enum class StripMeasure : uint8_t { grey, gradient };

// out[c] = entropy of columns c - window_cols/2 .. c + (window_cols-1)/2 (mod width).
// Fails (invalid_argument) when the strip is invalid, narrower than 12 or wider than
// kMaxStripColumns columns, lower than 3 rows, window_cols is not in [1, width], max_out < width,
// or the window holds more than 65535 pixels.
Status strip_column_entropy(const GreyView& strip, int window_cols, StripMeasure m, float* out, int max_out);

// Azimuth in degrees (clockwise from the strip's heading, [0, 360)) that column c of a strip
// of the given width looks at: c + 0.5 - width/2 columns from the centre, scaled to 360 degrees.
float strip_column_azimuth_deg(int c, int width);

}  // namespace lrnav
