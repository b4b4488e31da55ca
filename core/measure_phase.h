// SPDX-License-Identifier: MIT
// Heading measure 3: aggregate Sobel phase (section 3.3), refined.
// The dissertation sums the gradient phase phi(x, y) over each vertical slice and takes the
// column where the phases of the left and right sides balance (argmin AP(x)). The cue is that
// the edges of a corridor point down its length, i.e. towards the vanishing point. We use the
// same Sobel phases, but let each edge pixel say where its edge line meets the horizon row
// y_h (the camera is level): with gradient (gx, gy) at (x, y) the edge direction is
// (-gy, gx), so
//   x_h = x + (y_h - y) * (-gy / gx),
// and the column is the peak of the histogram of x_h weighted by the gradient magnitude
// (a vote in which the left and right edges balance exactly at the corridor's centre).
// Near-vertical edges (door frames: they carry no heading), near-horizontal edges and pixels
// within 1.5 rows of the horizon (unstable intersection) do not vote. The peak is refined by
// a parabola on the [1 2 1]-smoothed vote histogram (docs/algorithms/heading.md).
#pragma once

#include <array>

#include "core/column_estimate.h"
#include "core/frame.h"
#include "core/frame_stats.h"

namespace lrnav {

// Vote histogram over columns -0.5 .. W-0.5 in half-pixel cells (2W cells, cell j centred
// at column (j - 0.5) / 2). Returns the total vote weight.
template <int W, int H>
float phase_votes(const Frame<W, H>& f, float horizon_row, std::array<float, 2 * W>& votes);

// horizon_row in W x H pixel coordinates; (H - 1) / 2 for a level camera.
template <int W, int H>
ColumnEstimate measure_phase(const Frame<W, H>& f, const FrameStats& st, float horizon_row);

}  // namespace lrnav
