// SPDX-License-Identifier: MIT
// The walls of a world: the boundary of the union of its corridor rectangles as axis-aligned
// segments, with the queries the renderer, the base and the scoring need (ray cast, point on
// floor, footprint collision and clearance). Built once; every query is allocation-free.
#pragma once

#include <cstdint>
#include <vector>

#include "drivers/sim/world.h"

namespace lrnav::sim {

// An axis-aligned wall. axis 0: runs along x at z = c, from a0 to a1; axis 1: runs along z at
// x = c. open_side (+1/-1) is the direction of the floor across the wall (+z/+x side or not).
struct WallSegment {
  float a0 = 0.0f, a1 = 0.0f, c = 0.0f;
  uint8_t axis = 0;
  int8_t open_side = 1;
  bool end_wall = false;  // on the short side of its corridor: rendered in the end-wall style
  float length() const { return a1 - a0; }
};

// An oriented rectangle on the floor: the robot's footprint. yaw as in world.h.
struct Footprint {
  double x_m = 0.0, z_m = 0.0, yaw_deg = 0.0;
  double length_m = 0.50;  // along the heading (Pioneer 3-AT)
  double width_m = 0.49;
};

struct RayHit {
  float t = 0.0f;      // distance along the (unit) ray, metres
  int segment = -1;    // index into segments(), -1 if nothing was hit
};

class WallMap {
 public:
  // Extracts the boundary. Rectangles must be non-degenerate (validate_world checks).
  void build(const std::vector<Rect>& corridors);

  const std::vector<WallSegment>& segments() const { return segments_; }
  const std::vector<Rect>& corridors() const { return rects_; }
  // Bounding box of the floor.
  double min_x() const { return min_x_; }
  double min_z() const { return min_z_; }
  double max_x() const { return max_x_; }
  double max_z() const { return max_z_; }

  // True when (x, z) is on the floor (inside or on the edge of some corridor).
  bool on_floor(double x, double z) const;
  // Index of a corridor containing (x, z), -1 if none (a coarse grid makes this O(1)).
  int corridor_at(double x, double z) const;
  // Nearest wall along the unit ray (dx, dz) from (ox, oz), ignoring hits closer than 1 mm.
  RayHit cast(float ox, float oz, float dx, float dz) const;
  // Distance from the point to the nearest wall.
  double point_clearance(double x, double z) const;
  // Distance from the footprint to the nearest wall; 0 when it touches or crosses one or its
  // centre is off the floor.
  double clearance(const Footprint& f) const;
  bool collides(const Footprint& f) const { return clearance(f) <= 0.0; }

 private:
  void build_grid();
  std::vector<Rect> rects_;
  std::vector<WallSegment> segments_;
  double min_x_ = 0, min_z_ = 0, max_x_ = 0, max_z_ = 0;
  // Corridor lookup grid: cell -> first corridor containing the cell's centre region.
  static constexpr double kCell = 0.25;
  int grid_w_ = 0, grid_h_ = 0;
  std::vector<int16_t> grid_;  // -2: several candidates (scan), -1: none, else the index
};

}  // namespace lrnav::sim
