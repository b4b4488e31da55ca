// SPDX-License-Identifier: MIT
#include "drivers/sim/wall_map.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lrnav::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool on_any(const std::vector<Rect>& rects, double x, double z) {
  for (const Rect& r : rects) {
    if (r.contains(x, z)) return true;
  }
  return false;
}

double point_segment_distance(double x, double z, const WallSegment& s) {
  if (s.axis == 0) {
    const double dx = std::clamp(x, static_cast<double>(s.a0), static_cast<double>(s.a1)) - x;
    const double dz = s.c - z;
    return std::sqrt(dx * dx + dz * dz);
  }
  const double dz = std::clamp(z, static_cast<double>(s.a0), static_cast<double>(s.a1)) - z;
  const double dx = s.c - x;
  return std::sqrt(dx * dx + dz * dz);
}

// Does the segment p-q cross the box |u| <= hu, |w| <= hw? (Liang-Barsky clipping.)
bool segment_hits_box(double pu, double pw, double qu, double qw, double hu, double hw) {
  double t0 = 0.0, t1 = 1.0;
  const double du = qu - pu, dw = qw - pw;
  const double p[4] = {-du, du, -dw, dw};
  const double q[4] = {pu + hu, hu - pu, pw + hw, hw - pw};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
    } else {
      const double r = q[i] / p[i];
      if (p[i] < 0.0) {
        t0 = std::max(t0, r);
      } else {
        t1 = std::min(t1, r);
      }
      if (t0 > t1) return false;
    }
  }
  return true;
}

double point_box_distance(double u, double w, double hu, double hw) {
  const double du = std::max(std::fabs(u) - hu, 0.0);
  const double dw = std::max(std::fabs(w) - hw, 0.0);
  return std::sqrt(du * du + dw * dw);
}

}  // namespace

void WallMap::build(const std::vector<Rect>& corridors) {
  rects_ = corridors;
  segments_.clear();
  min_x_ = min_z_ = std::numeric_limits<double>::max();
  max_x_ = max_z_ = std::numeric_limits<double>::lowest();
  for (const Rect& r : rects_) {
    min_x_ = std::min(min_x_, r.x0);
    min_z_ = std::min(min_z_, r.z0);
    max_x_ = std::max(max_x_, r.x1);
    max_z_ = std::max(max_z_, r.z1);
  }
  constexpr double kEps = 1e-4;
  std::vector<WallSegment> pieces;
  std::vector<double> cuts;
  for (const Rect& r : rects_) {
    struct Edge {
      uint8_t axis;
      double c, a0, a1;
      int8_t open;
      bool short_side;
    };
    const bool long_z = r.length_z() > r.width_x();
    const bool long_x = r.width_x() > r.length_z();
    const Edge edges[4] = {
        {0, r.z0, r.x0, r.x1, +1, long_z}, {0, r.z1, r.x0, r.x1, -1, long_z},
        {1, r.x0, r.z0, r.z1, +1, long_x}, {1, r.x1, r.z0, r.z1, -1, long_x}};
    for (const Edge& e : edges) {
      cuts.assign({e.a0, e.a1});
      for (const Rect& o : rects_) {
        const double b0 = e.axis == 0 ? o.x0 : o.z0;
        const double b1 = e.axis == 0 ? o.x1 : o.z1;
        if (b0 > e.a0 && b0 < e.a1) cuts.push_back(b0);
        if (b1 > e.a0 && b1 < e.a1) cuts.push_back(b1);
      }
      std::sort(cuts.begin(), cuts.end());
      for (size_t i = 0; i + 1 < cuts.size(); ++i) {
        if (cuts[i + 1] - cuts[i] < 1e-9) continue;
        const double m = 0.5 * (cuts[i] + cuts[i + 1]);
        const double out_c = e.c - e.open * kEps;  // just behind the wall
        const bool open_behind = e.axis == 0 ? on_any(rects_, m, out_c) : on_any(rects_, out_c, m);
        if (open_behind) continue;
        WallSegment s;
        s.axis = e.axis;
        s.c = static_cast<float>(e.c);
        s.a0 = static_cast<float>(cuts[i]);
        s.a1 = static_cast<float>(cuts[i + 1]);
        s.open_side = e.open;
        s.end_wall = e.short_side;
        pieces.push_back(s);
      }
    }
  }
  // Merge collinear touching pieces with the same open side.
  std::sort(pieces.begin(), pieces.end(), [](const WallSegment& a, const WallSegment& b) {
    if (a.axis != b.axis) return a.axis < b.axis;
    if (a.c != b.c) return a.c < b.c;
    if (a.open_side != b.open_side) return a.open_side < b.open_side;
    return a.a0 < b.a0;
  });
  for (const WallSegment& p : pieces) {
    if (!segments_.empty()) {
      WallSegment& b = segments_.back();
      if (b.axis == p.axis && b.c == p.c && b.open_side == p.open_side && p.a0 <= b.a1 + 1e-5f) {
        b.a1 = std::max(b.a1, p.a1);
        b.end_wall = b.end_wall && p.end_wall;
        continue;
      }
    }
    segments_.push_back(p);
  }
  build_grid();
}

void WallMap::build_grid() {
  grid_w_ = static_cast<int>(std::ceil((max_x_ - min_x_) / kCell)) + 1;
  grid_h_ = static_cast<int>(std::ceil((max_z_ - min_z_) / kCell)) + 1;
  grid_.assign(static_cast<size_t>(grid_w_) * static_cast<size_t>(grid_h_), -1);
  for (int gz = 0; gz < grid_h_; ++gz) {
    for (int gx = 0; gx < grid_w_; ++gx) {
      const double cx0 = min_x_ + gx * kCell, cz0 = min_z_ + gz * kCell;
      const double cx1 = cx0 + kCell, cz1 = cz0 + kCell;
      int found = -1;
      for (size_t i = 0; i < rects_.size(); ++i) {
        const Rect& r = rects_[i];
        const bool overlaps = r.x0 <= cx1 && r.x1 >= cx0 && r.z0 <= cz1 && r.z1 >= cz0;
        if (!overlaps) continue;
        const bool covers = r.x0 <= cx0 && r.x1 >= cx1 && r.z0 <= cz0 && r.z1 >= cz1;
        if (covers && found == -1) {
          found = static_cast<int>(i);  // first full cover wins, as a scan would
          break;
        }
        found = -2;  // partly covered by this one: needs a scan
        break;
      }
      grid_[static_cast<size_t>(gz * grid_w_ + gx)] = static_cast<int16_t>(found);
    }
  }
}

int WallMap::corridor_at(double x, double z) const {
  if (grid_.empty()) return -1;
  const int gx = static_cast<int>(std::floor((x - min_x_) / kCell));
  const int gz = static_cast<int>(std::floor((z - min_z_) / kCell));
  if (gx < 0 || gz < 0 || gx >= grid_w_ || gz >= grid_h_) return -1;
  const int g = grid_[static_cast<size_t>(gz * grid_w_ + gx)];
  if (g != -2) return g;
  for (size_t i = 0; i < rects_.size(); ++i) {
    if (rects_[i].contains(x, z)) return static_cast<int>(i);
  }
  return -1;
}

bool WallMap::on_floor(double x, double z) const { return corridor_at(x, z) >= 0; }

RayHit WallMap::cast(float ox, float oz, float dx, float dz) const {
  RayHit best;
  best.t = std::numeric_limits<float>::max();
  const float idx = std::fabs(dx) > 1e-9f ? 1.0f / dx : 0.0f;
  const float idz = std::fabs(dz) > 1e-9f ? 1.0f / dz : 0.0f;
  const int n = static_cast<int>(segments_.size());
  for (int i = 0; i < n; ++i) {
    const WallSegment& s = segments_[static_cast<size_t>(i)];
    float t, a;
    if (s.axis == 0) {
      if (idz == 0.0f) continue;
      t = (s.c - oz) * idz;
      if (t <= 1e-3f || t >= best.t) continue;
      a = ox + t * dx;
    } else {
      if (idx == 0.0f) continue;
      t = (s.c - ox) * idx;
      if (t <= 1e-3f || t >= best.t) continue;
      a = oz + t * dz;
    }
    if (a < s.a0 || a > s.a1) continue;
    best.t = t;
    best.segment = i;
  }
  if (best.segment < 0) best.t = 0.0f;
  return best;
}

double WallMap::point_clearance(double x, double z) const {
  double best = std::numeric_limits<double>::max();
  for (const WallSegment& s : segments_) best = std::min(best, point_segment_distance(x, z, s));
  return best;
}

double WallMap::clearance(const Footprint& f) const {
  if (!on_floor(f.x_m, f.z_m)) return 0.0;
  const double yaw = f.yaw_deg * kPi / 180.0;
  const double fx = std::sin(yaw), fz = std::cos(yaw);   // forward
  const double rx = std::cos(yaw), rz = -std::sin(yaw);  // right
  const double hu = 0.5 * f.length_m, hw = 0.5 * f.width_m;
  const double radius = std::sqrt(hu * hu + hw * hw);
  double corners[4][2];
  for (int i = 0; i < 4; ++i) {
    const double su = (i & 1) ? hu : -hu, sw = (i & 2) ? hw : -hw;
    corners[i][0] = f.x_m + su * fx + sw * rx;
    corners[i][1] = f.z_m + su * fz + sw * rz;
  }
  double best = std::numeric_limits<double>::max();
  for (const WallSegment& s : segments_) {
    const double dc = point_segment_distance(f.x_m, f.z_m, s);
    if (dc - radius >= best) continue;
    // Endpoints in the box frame.
    double ex[2], ez[2];
    if (s.axis == 0) {
      ex[0] = s.a0; ex[1] = s.a1; ez[0] = ez[1] = s.c;
    } else {
      ez[0] = s.a0; ez[1] = s.a1; ex[0] = ex[1] = s.c;
    }
    double u[2], w[2];
    for (int k = 0; k < 2; ++k) {
      const double px = ex[k] - f.x_m, pz = ez[k] - f.z_m;
      u[k] = px * fx + pz * fz;
      w[k] = px * rx + pz * rz;
    }
    if (segment_hits_box(u[0], w[0], u[1], w[1], hu, hw)) return 0.0;
    double d = std::min(point_box_distance(u[0], w[0], hu, hw), point_box_distance(u[1], w[1], hu, hw));
    for (const auto& c : corners) d = std::min(d, point_segment_distance(c[0], c[1], s));
    best = std::min(best, d);
  }
  return best;
}

}  // namespace lrnav::sim
