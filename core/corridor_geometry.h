// SPDX-License-Identifier: MIT
// The minimalistic three-line corridor model (dissertation section 7.1, 7.2; Figures 7.4, 8.12):
//  1. Orientation line (7.1.1): a vertical line at column
//        f = (a_l f_l + a_h f_h + a_s f_s) / (a_l + a_h + a_s)
//     over the valid ones of the bright-pixel (lights), entropy and symmetry columns,
//     a = 0.8, 0.1, 0.1. When the lights are invalid the weights of the other two are
//     renormalised (0.5, 0.5); with none valid there is no geometry.
//  2. Wall-floor boundary (7.1.2), a low-resolution adaptation of Li and Birchfield's floor
//     segmentation: for every column x and every row y below the horizon the candidate
//     boundary between rows y and y+1 gets
//        Phi = w_s S + w_h Hm + w_b B
//     with S the structure score (|I(x,y+1) - I(x,y)| smoothed [1 2 1]/4 along the row, over
//     its frame maximum), Hm the homogeneity score (1 - sd of the column below the candidate
//     over 32 grey levels, clamped) and B the bottom score ((y - y0) / (H - 1 - y0), lower is
//     better). At low resolution the structure score is the reliable one and the bottom score
//     the weak one, so w_s, w_h, w_b = 0.6, 0.3, 0.1. The best candidate of each column, when its
//     gradient is at least min_step grey levels, is a boundary point; neighbouring points
//     differing by at most one row form horizontal segments, and segments shorter than
//     l_h = ln(eta d) pixels (d the frame diagonal, eta = 5) are dropped.
//  3. The points left and right of the orientation line are fitted jointly by least squares
//     with two lines through one point of the orientation line, y = a_L (x - x_v) + y_v and
//     y = a_R (x - x_v) + y_v (unknowns a_L, a_R, y_v; two passes, the second without points
//     more than 1.5 px off): the three lines meet at the vanishing point (x_v, y_v). With a
//     known pitch (vp_on_horizon) y_v is the horizon row and only the slopes are fitted; x_v is
//     searched near the orientation line for the smallest robust residual. A side
//     needs min_points points over at least min_span columns, a falling slope on the left and a
//     rising one on the right; otherwise it is invalid and never drawn.
//  4. Width and lateral position (7.2.2-7.2.3): two points of each boundary (the bottom row and
//     half-way up to the vanishing point) are taken to the floor by the homography; the
//     perpendicular distances d_L, d_R of the camera from the two wall lines give
//     width = d_L + d_R and lateral = (d_L - d_R) / 2, positive right of the centre line.
// All image coordinates are 32-pixel coordinates (pixel i's centre at i) whatever W x H.
#pragma once

#include <cstdint>

#include "core/column_estimate.h"
#include "core/floor_homography.h"
#include "core/frame.h"
#include "core/status.h"

namespace lrnav {

struct GeometryColumns {
  ColumnEstimate lights, entropy, symmetry;  // 32-pixel columns
};

struct GeometryParams {
  float w_lights = 0.8f, w_entropy = 0.1f, w_symmetry = 0.1f;
  float w_structure = 0.6f, w_homogeneity = 0.3f, w_bottom = 0.1f;
  float horizon_row = -1.0f;  // 32-pixel rows; < 0: 11.5 (level camera); candidates lie below it
  float min_step = 6.0f;      // grey levels: weaker edges are no boundary
  float structure_saturation = 48.0f;  // grey levels: stronger edges all score S = 1
  float eta = 5.0f;           // l_h = ln(eta * diagonal)
  float min_slope = 0.08f;    // |dy/dx| of a wall's boundary segment; flatter ones are end walls
  float vp_search_px = 6.0f;  // the split is searched this far either side of the orientation line
  bool vp_on_horizon = true;  // the vanishing point lies on the horizon row (known pitch)
  int min_points = 4;         // per side
  int min_span = 3;           // columns per side
};

struct BoundaryLine {
  float a = 0, b = 0;  // y = a x + b, 32-pixel coordinates
  int n_points = 0;
  bool valid = false;
};

struct CorridorGeometry {
  bool orientation_valid = false;
  float orientation_col = 0;  // the orientation line x = orientation_col
  bool vp_valid = false;      // at least one boundary line through the vanishing point
  float vp_x = 0, vp_y = 0;
  BoundaryLine left, right;
  bool metric_valid = false;  // both lines and a homography: width and lateral are set
  float width_m = 0, lateral_m = 0;
  int n_boundary = 0;         // boundary points kept (after segment length)
};

template <int W, int H>
Status corridor_geometry(const Frame<W, H>& f, const GeometryColumns& cols, const FloorHomography& floor,
                         const GeometryParams& p, CorridorGeometry& out);

// Joint least-squares fit of two lines through a common point on x = xv (step 3 above):
// points (x, y, side) with side -1 left, +1 right. Returns false when either side has fewer
// than two points or the system is singular. Exposed for the unit tests.
// With fix_yv the lines pass through (xv, yv) as given and only the slopes are fitted.
bool fit_lines_through_column(const float* x, const float* y, const int8_t* side, int n, float xv, bool fix_yv,
                              float& a_left, float& a_right, float& yv);

// Width and lateral position from two boundary lines and the floor homography (step 4).
bool corridor_width_lateral(const BoundaryLine& left, const BoundaryLine& right, float vp_y,
                            const FloorHomography& floor, float& width_m, float& lateral_m);

}  // namespace lrnav
