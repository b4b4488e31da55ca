// SPDX-License-Identifier: MIT
#include "core/corridor_geometry.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/LU>

#include "core/frame_sizes.h"

namespace lrnav {
namespace {

bool params_ok(const GeometryParams& p) {
  auto nonneg = [](float v) { return std::isfinite(v) && v >= 0.0f; };
  return nonneg(p.w_lights) && nonneg(p.w_entropy) && nonneg(p.w_symmetry) && nonneg(p.w_structure) &&
         nonneg(p.w_homogeneity) && nonneg(p.w_bottom) && std::isfinite(p.horizon_row) && p.horizon_row < 23.0f &&
         nonneg(p.min_step) && nonneg(p.min_slope) && nonneg(p.vp_search_px) && p.vp_search_px <= 16.0f && std::isfinite(p.eta) && p.eta > 0.0f && p.min_points >= 2 && p.min_span >= 1;
}

// Distance of the origin from the floor line through a and b.
float origin_distance(FloorPoint a, FloorPoint b) {
  const float dx = b.x - a.x, dz = b.z - a.z;
  const float len = std::sqrt(dx * dx + dz * dz);
  if (!(len > 1e-6f)) return -1.0f;
  return std::fabs(dx * (-a.z) - dz * (-a.x)) / len;
}

}  // namespace

bool fit_lines_through_column(const float* x, const float* y, const int8_t* side, int n, float xv, bool fix_yv,
                              float& a_left, float& a_right, float& yv) {
  if (fix_yv) {
    // y_v given: each slope on its own, a = sum dx (y - y_v) / sum dx^2.
    double sl[2] = {0, 0}, sxx[2] = {0, 0};
    int cnt[2] = {0, 0};
    for (int i = 0; i < n; ++i) {
      if (side[i] == 0) continue;
      const int k = side[i] < 0 ? 0 : 1;
      const double dx = static_cast<double>(x[i] - xv);
      sl[k] += dx * static_cast<double>(y[i] - yv);
      sxx[k] += dx * dx;
      ++cnt[k];
    }
    if (cnt[0] < 2 || cnt[1] < 2 || sxx[0] < 1e-9 || sxx[1] < 1e-9) return false;
    a_left = static_cast<float>(sl[0] / sxx[0]);
    a_right = static_cast<float>(sl[1] / sxx[1]);
    return std::isfinite(a_left) && std::isfinite(a_right);
  }
  // Unknowns (a_L, a_R, y_v): residual y_i - a_side (x_i - xv) - y_v.
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  int nl = 0, nr = 0;
  for (int i = 0; i < n; ++i) {
    if (side[i] == 0) continue;
    const double dx = static_cast<double>(x[i] - xv);
    const Eigen::Vector3d row(side[i] < 0 ? dx : 0.0, side[i] > 0 ? dx : 0.0, 1.0);
    ata += row * row.transpose();
    atb += row * static_cast<double>(y[i]);
    (side[i] < 0 ? nl : nr) += 1;
  }
  if (nl < 2 || nr < 2) return false;
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(ata);
  if (lu.rank() < 3) return false;
  const Eigen::Vector3d s = lu.solve(atb);
  if (!s.allFinite()) return false;
  a_left = static_cast<float>(s(0));
  a_right = static_cast<float>(s(1));
  yv = static_cast<float>(s(2));
  return true;
}

bool corridor_width_lateral(const BoundaryLine& left, const BoundaryLine& right, float vp_y,
                            const FloorHomography& floor, float& width_m, float& lateral_m) {
  if (!left.valid || !right.valid || !floor.valid) return false;
  std::array<float, 2> d{};
  const BoundaryLine* lines[2] = {&left, &right};
  for (int s = 0; s < 2; ++s) {
    const BoundaryLine& l = *lines[s];
    if (std::fabs(l.a) < 1e-4f) return false;
    const float v1 = 23.0f, v2 = vp_y + 0.5f * (23.0f - vp_y);
    FloorPoint p1, p2;
    if (!image_to_floor(floor, ImagePoint{(v1 - l.b) / l.a, v1}, p1) ||
        !image_to_floor(floor, ImagePoint{(v2 - l.b) / l.a, v2}, p2)) {
      return false;
    }
    d[static_cast<size_t>(s)] = origin_distance(p1, p2);
    if (d[static_cast<size_t>(s)] < 0.0f) return false;
  }
  width_m = d[0] + d[1];
  lateral_m = 0.5f * (d[0] - d[1]);
  return std::isfinite(width_m) && std::isfinite(lateral_m);
}

template <int W, int H>
Status corridor_geometry(const Frame<W, H>& f, const GeometryColumns& cols, const FloorHomography& floor,
                         const GeometryParams& p, CorridorGeometry& out) {
  out = CorridorGeometry{};
  if (!params_ok(p)) return Errc::invalid_argument;
  const float sx = 32.0f / static_cast<float>(W), sy = 24.0f / static_cast<float>(H);
  auto to32x = [&](float x) { return (x + 0.5f) * sx - 0.5f; };
  auto to32y = [&](float y) { return (y + 0.5f) * sy - 0.5f; };

  // 1. Orientation line.
  float wsum = 0.0f, csum = 0.0f;
  const ColumnEstimate* c[3] = {&cols.lights, &cols.entropy, &cols.symmetry};
  const float w[3] = {p.w_lights, p.w_entropy, p.w_symmetry};
  for (int i = 0; i < 3; ++i) {
    if (c[i]->valid && std::isfinite(c[i]->col) && w[i] > 0.0f) {
      wsum += w[i];
      csum += w[i] * c[i]->col;
    }
  }
  if (!(wsum > 0.0f)) return {};
  out.orientation_valid = true;
  out.orientation_col = csum / wsum;

  // 2. Boundary candidates below the horizon.
  const float horizon32 = p.horizon_row < 0.0f ? 11.5f : p.horizon_row;
  const int y0 = std::max(0, static_cast<int>(std::floor((horizon32 + 0.5f) / sy - 0.5f)) + 1);
  if (y0 > H - 3) return {};
  std::array<std::array<float, H>, W> grad{};
  float gmax = 0.0f;
  for (int x = 0; x < W; ++x) {
    for (int y = y0; y < H - 1; ++y) {
      auto g = [&](int xx) { return std::fabs(static_cast<float>(f.at(xx, y + 1)) - static_cast<float>(f.at(xx, y))); };
      const float gl = g(x > 0 ? x - 1 : x), gc = g(x), gr = g(x < W - 1 ? x + 1 : x);
      grad[static_cast<size_t>(x)][static_cast<size_t>(y)] = 0.25f * gl + 0.5f * gc + 0.25f * gr;
      gmax = std::max(gmax, grad[static_cast<size_t>(x)][static_cast<size_t>(y)]);
    }
  }
  if (!(gmax >= p.min_step)) return {};
  std::array<int, W> row{};  // boundary between rows row[x] and row[x]+1, or -1
  for (int x = 0; x < W; ++x) {
    float best = -1.0f;
    int best_y = -1;
    for (int y = y0; y < H - 1; ++y) {
      const float gv = grad[static_cast<size_t>(x)][static_cast<size_t>(y)];
      if (gv < p.min_step) continue;
      float m = 0.0f, m2 = 0.0f;
      int n = 0;
      for (int yy = y + 1; yy < H; ++yy) {
        const float v = f.at(x, yy);
        m += v;
        m2 += v * v;
        ++n;
      }
      m /= static_cast<float>(n);
      const float sd = std::sqrt(std::max(0.0f, m2 / static_cast<float>(n) - m * m));
      const float hom = std::clamp(1.0f - sd / 32.0f, 0.0f, 1.0f);
      const float bottom = static_cast<float>(y - y0) / static_cast<float>(std::max(1, H - 2 - y0));
      const float structure = std::min(1.0f, gv / std::min(gmax, p.structure_saturation));
      const float phi = p.w_structure * structure + p.w_homogeneity * hom + p.w_bottom * bottom;
      if (phi > best) {
        best = phi;
        best_y = y;
      }
    }
    row[static_cast<size_t>(x)] = best_y;
  }
  // Horizontal segments of at least l_h columns.
  const float diag = std::sqrt(static_cast<float>(W * W + H * H));
  const int lh = std::max(2, static_cast<int>(std::lround(std::log(p.eta * diag))));
  std::array<float, W> px{}, py{}, pslope{};
  int n = 0;
  for (int x = 0; x < W;) {
    if (row[static_cast<size_t>(x)] < 0) {
      ++x;
      continue;
    }
    int e = x + 1;
    while (e < W && row[static_cast<size_t>(e)] >= 0 &&
           std::abs(row[static_cast<size_t>(e)] - row[static_cast<size_t>(e - 1)]) <= 1) {
      ++e;
    }
    if (e - x >= lh) {
      const int first = n;
      for (int k = x; k < e; ++k) {
        px[static_cast<size_t>(n)] = to32x(static_cast<float>(k));
        py[static_cast<size_t>(n)] = to32y(static_cast<float>(row[static_cast<size_t>(k)]) + 0.5f);
        ++n;
      }
      // Local slope of each point: least squares over the points of its segment within
      // lh/2 columns (a segment may bend at the vanishing point, where both walls meet).
      const int half = std::max(1, lh / 2);
      for (int i = first; i < n; ++i) {
        double sxx = 0, sxy = 0, sx1 = 0, sy1 = 0;
        int cnt = 0;
        for (int j = std::max(first, i - half); j <= std::min(n - 1, i + half); ++j) {
          const double X = px[static_cast<size_t>(j)], Y = py[static_cast<size_t>(j)];
          sxx += X * X;
          sxy += X * Y;
          sx1 += X;
          sy1 += Y;
          ++cnt;
        }
        const double den = cnt * sxx - sx1 * sx1;
        pslope[static_cast<size_t>(i)] = den > 1e-9 ? static_cast<float>((cnt * sxy - sx1 * sy1) / den) : 0.0f;
      }
    }
    x = e;
  }
  out.n_boundary = n;

  // 3. Lines through one point of the orientation line. A point belongs to the side of x_v
  // it lies on when its segment slopes the way that side's wall does (falling to the left,
  // rising to the right, at least min_slope); horizontal segments (the end wall, floor tiles)
  // belong to neither. x_v is searched within vp_search_px of the orientation line for the
  // smallest robust cost sum min(r^2, 1.5^2) (points on no side count 1.5^2).
  std::array<int8_t, W> side{};
  auto assign = [&](float xv_try) {
    for (int i = 0; i < n; ++i) {
      const float X = px[static_cast<size_t>(i)], sl = pslope[static_cast<size_t>(i)];
      int8_t sd = 0;
      if (X < xv_try - 0.5f && sl <= -p.min_slope) sd = -1;
      if (X > xv_try + 0.5f && sl >= p.min_slope) sd = 1;
      side[static_cast<size_t>(i)] = sd;
    }
  };
  constexpr float kTau2 = 1.5f * 1.5f;
  auto fit = [&](float xv_try, float& al_o, float& ar_o, float& yv_o) -> float {
    assign(xv_try);
    float cost = 0.0f;
    for (int pass = 0; pass < 2; ++pass) {
      if (p.vp_on_horizon) yv_o = horizon32;
      if (!fit_lines_through_column(px.data(), py.data(), side.data(), n, xv_try, p.vp_on_horizon, al_o, ar_o, yv_o)) {
        return -1.0f;
      }
      cost = 0.0f;
      for (int i = 0; i < n; ++i) {
        const int8_t sd = side[static_cast<size_t>(i)];
        if (sd == 0) {
          cost += kTau2;
          continue;
        }
        const float r = py[static_cast<size_t>(i)] - ((sd < 0 ? al_o : ar_o) * (px[static_cast<size_t>(i)] - xv_try) + yv_o);
        cost += std::min(r * r, kTau2);
        if (pass == 0 && r * r > kTau2) side[static_cast<size_t>(i)] = 0;
      }
    }
    return cost;
  };
  float best_cost = -1.0f, xv = out.orientation_col, al = 0, ar = 0, yv = 0;
  const int steps = static_cast<int>(std::lround(p.vp_search_px / 0.25f));
  for (int j = 0; j <= 2 * steps; ++j) {  // 0, -1, +1, -2, ...: ties go to the nearest split
    const int k = (j % 2 == 1 ? -1 : 1) * ((j + 1) / 2);
    const float xt = out.orientation_col + 0.25f * static_cast<float>(k);
    float a1 = 0, a2 = 0, y1 = 0;
    const float cost = fit(xt, a1, a2, y1);
    if (cost < 0.0f) continue;
    // Ties (equal cost) go to the split nearest the orientation line.
    if (best_cost < 0.0f || cost < best_cost - 1e-4f) {
      best_cost = cost;
      xv = xt;
      al = a1;
      ar = a2;
      yv = y1;
    }
  }
  auto side_ok = [&](int sd) {
    int cnt = 0;
    float lo = 1e9f, hi = -1e9f;
    for (int i = 0; i < n; ++i) {
      if (side[static_cast<size_t>(i)] != sd) continue;
      ++cnt;
      lo = std::min(lo, px[static_cast<size_t>(i)]);
      hi = std::max(hi, px[static_cast<size_t>(i)]);
    }
    return cnt >= p.min_points && hi - lo + 1.0f >= static_cast<float>(p.min_span);
  };
  if (best_cost >= 0.0f) {
    fit(xv, al, ar, yv);  // restores the sides of the best split
    if (side_ok(-1) && side_ok(1) && al <= -p.min_slope && ar >= p.min_slope && yv < 23.0f) {
      out.left = BoundaryLine{al, yv - al * xv, 0, true};
      out.right = BoundaryLine{ar, yv - ar * xv, 0, true};
    }
  }
  if (!out.left.valid) {
    // One side alone: its own line, through the orientation line at its own height.
    xv = out.orientation_col;
    assign(xv);
    for (int sd : {-1, 1}) {
      double sxx = 0, sxy = 0, sx1 = 0, sy1 = 0;
      int cnt = 0;
      for (int i = 0; i < n; ++i) {
        if (side[static_cast<size_t>(i)] != sd) continue;
        const double X = px[static_cast<size_t>(i)], Y = py[static_cast<size_t>(i)];
        sxx += X * X;
        sxy += X * Y;
        sx1 += X;
        sy1 += Y;
        ++cnt;
      }
      const double den = cnt * sxx - sx1 * sx1;
      if (cnt < 2 || std::fabs(den) < 1e-9) continue;
      const float a = static_cast<float>((cnt * sxy - sx1 * sy1) / den);
      const float b = static_cast<float>((sy1 - a * sx1) / cnt);
      const bool slope_ok = sd < 0 ? a <= -p.min_slope : a >= p.min_slope;
      if (!side_ok(sd) || !slope_ok) continue;
      BoundaryLine& l = sd < 0 ? out.left : out.right;
      l = BoundaryLine{a, b, 0, true};
    }
    if (out.left.valid && out.right.valid) {
      out.right = BoundaryLine{};  // two lines that do not meet on the orientation line: keep neither pair
      out.left = BoundaryLine{};
    }
  }
  for (int sd : {-1, 1}) {
    BoundaryLine& l = sd < 0 ? out.left : out.right;
    if (!l.valid) continue;
    for (int i = 0; i < n; ++i) l.n_points += side[static_cast<size_t>(i)] == sd ? 1 : 0;
  }
  if (out.left.valid || out.right.valid) {
    out.vp_valid = true;
    out.vp_x = xv;
    out.vp_y = out.left.valid ? out.left.a * xv + out.left.b : out.right.a * xv + out.right.b;
  }
  // 4. Width and lateral position.
  if (out.left.valid && out.right.valid && floor.valid) {
    out.metric_valid = corridor_width_lateral(out.left, out.right, out.vp_y, floor, out.width_m, out.lateral_m);
  }
  return {};
}

#define LRNAV_INSTANTIATE(W, H)                                                                              \
  template Status corridor_geometry<W, H>(const Frame<W, H>&, const GeometryColumns&, const FloorHomography&, \
                                          const GeometryParams&, CorridorGeometry&);
LRNAV_FOR_EACH_FRAME_SIZE(LRNAV_INSTANTIATE)
#undef LRNAV_INSTANTIATE

}  // namespace lrnav
