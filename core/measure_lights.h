// SPDX-License-Identifier: MIT
// Heading measure 5: median column of the bright pixels (section 3.5).
// 2-means on the grey levels of the upper half of the frame (iterated on the 256-level
// histogram from centres at the minimum and maximum); the median column of the brighter
// cluster is the corridor centre (a median, so that a specular reflection on one wall does
// not pull it). The median is interpolated within its column (sub-pixel).
// Refinement: with auto exposure the lit walls are as bright as the lamps at 32x24, so the
// bright cluster is split into 8-connected blobs and only compact blobs (at most
// max_blob_pixels) that do not reach the bottom row of the upper half are lights: a wall
// always extends down through the horizon, a lamp is an island in the dark ceiling.
// Refinement 2 (horizon_fit): the lamps' blob centroids are fitted by a robust line and the
// column where it meets the horizon row is returned instead of the median when the line
// carries at least half the light pixels (see measure_lights.cpp); the median moves with the
// robot's lateral offset, the horizon crossing does not.
// Option (appendix C, Ullman): keep only bright pixels whose local contrast
// (I - m) / (I + m) against the mean m of their 8 neighbours' darker half exceeds a
// threshold, which rejects broad reflections and keeps compact light sources.
// Invalid when the two clusters are not well separated (no lights: the split is then
// ceiling against walls) or the bright cluster is too large to be lights.
#pragma once

#include <cstdint>

#include "core/column_estimate.h"
#include "core/frame.h"
#include "core/frame_stats.h"

namespace lrnav {

struct LightsParams {
  int min_separation = 20;        // grey levels between the two cluster centres
  float max_bright_fraction = 0.35f;  // of the upper half's pixels
  int max_blob_pixels = 0;        // largest light blob; 0: W * H / 48 (16 at 32x24)
  bool ullman_contrast = false;   // appendix C local-contrast test
  float min_local_contrast = 0.1f;
  bool horizon_fit = false;       // extrapolate the row of lamps to the horizon (see above)
};

struct TwoMeans {
  float dark = 0.0f, bright = 0.0f;  // cluster centres
  int threshold = 256;               // a pixel is bright when v >= threshold
};

// 2-means of the grey levels in rows [0, rows) of f.
template <int W, int H>
TwoMeans two_means(const Frame<W, H>& f, int rows);

// horizon_row in frame pixels (< 0: (H - 1) / 2, a level camera).
template <int W, int H>
ColumnEstimate measure_lights(const Frame<W, H>& f, const FrameStats& st, const LightsParams& p,
                              float horizon_row = -1.0f);

}  // namespace lrnav
