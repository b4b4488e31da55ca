// SPDX-License-Identifier: MIT
#include "drivers/sim/score.h"

#include <algorithm>
#include <cmath>

namespace lrnav::sim {

void Scorer::init(const WallMap& map, const ScoreParams& params) {
  map_ = &map;
  p_ = params;
  ox_ = map.min_x();
  oz_ = map.min_z();
  gw_ = std::max(1, static_cast<int>(std::ceil((map.max_x() - ox_) / p_.cell_m)));
  gh_ = std::max(1, static_cast<int>(std::ceil((map.max_z() - oz_) / p_.cell_m)));
  cell_.assign(static_cast<size_t>(gw_) * static_cast<size_t>(gh_), 0);
  floor_cells_ = visited_cells_ = 0;
  for (int gz = 0; gz < gh_; ++gz) {
    for (int gx = 0; gx < gw_; ++gx) {
      const double x = ox_ + (gx + 0.5) * p_.cell_m, z = oz_ + (gz + 0.5) * p_.cell_m;
      if (map.on_floor(x, z)) {
        cell_[static_cast<size_t>(gz * gw_ + gx)] = 1;
        ++floor_cells_;
      }
    }
  }
  have_last_ = false;
  distance_ = 0.0;
  min_clearance_ = 1e9;
  last_clearance_ = 0.0;
}

void Scorer::mark(double x, double z) {
  const double r = p_.radius_m, r2 = r * r;
  const int gx0 = std::max(0, static_cast<int>(std::floor((x - r - ox_) / p_.cell_m)));
  const int gx1 = std::min(gw_ - 1, static_cast<int>(std::floor((x + r - ox_) / p_.cell_m)));
  const int gz0 = std::max(0, static_cast<int>(std::floor((z - r - oz_) / p_.cell_m)));
  const int gz1 = std::min(gh_ - 1, static_cast<int>(std::floor((z + r - oz_) / p_.cell_m)));
  for (int gz = gz0; gz <= gz1; ++gz) {
    const double dz = oz_ + (gz + 0.5) * p_.cell_m - z;
    for (int gx = gx0; gx <= gx1; ++gx) {
      const double dx = ox_ + (gx + 0.5) * p_.cell_m - x;
      uint8_t& c = cell_[static_cast<size_t>(gz * gw_ + gx)];
      if (c == 1 && dx * dx + dz * dz <= r2) {
        c = 2;
        ++visited_cells_;
      }
    }
  }
}

void Scorer::observe(const Footprint& f) {
  last_clearance_ = map_->clearance(f);
  min_clearance_ = std::min(min_clearance_, last_clearance_);
  if (!have_last_) {
    have_last_ = true;
    last_x_ = mark_x_ = f.x_m;
    last_z_ = mark_z_ = f.z_m;
    mark(f.x_m, f.z_m);
    return;
  }
  distance_ += std::hypot(f.x_m - last_x_, f.z_m - last_z_);
  last_x_ = f.x_m;
  last_z_ = f.z_m;
  // Mark along the path from the last mark in steps of at most half a cell.
  const double gap = std::hypot(f.x_m - mark_x_, f.z_m - mark_z_);
  const double step = 0.5 * p_.cell_m;
  if (gap < step) return;
  const int n = static_cast<int>(std::ceil(gap / step));
  for (int i = 1; i <= n; ++i) {
    const double a = static_cast<double>(i) / n;
    mark(mark_x_ + a * (f.x_m - mark_x_), mark_z_ + a * (f.z_m - mark_z_));
  }
  mark_x_ = f.x_m;
  mark_z_ = f.z_m;
}

double Scorer::coverage() const {
  return floor_cells_ > 0 ? static_cast<double>(visited_cells_) / floor_cells_ : 0.0;
}

double Scorer::corridor_coverage(int corridor) const {
  const auto& rects = map_->corridors();
  if (corridor < 0 || corridor >= static_cast<int>(rects.size())) return 0.0;
  const Rect& r = rects[static_cast<size_t>(corridor)];
  int total = 0, seen = 0;
  for (int gz = 0; gz < gh_; ++gz) {
    const double z = oz_ + (gz + 0.5) * p_.cell_m;
    if (z < r.z0 || z > r.z1) continue;
    for (int gx = 0; gx < gw_; ++gx) {
      const double x = ox_ + (gx + 0.5) * p_.cell_m;
      if (x < r.x0 || x > r.x1) continue;
      const uint8_t c = cell_[static_cast<size_t>(gz * gw_ + gx)];
      total += c != 0;
      seen += c == 2;
    }
  }
  return total > 0 ? static_cast<double>(seen) / total : 0.0;
}

int Scorer::corridors_visited() const {
  int n = 0;
  for (int i = 0; i < static_cast<int>(map_->corridors().size()); ++i) {
    n += corridor_coverage(i) >= p_.corridor_visited_fraction;
  }
  return n;
}

}  // namespace lrnav::sim
