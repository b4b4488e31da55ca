// SPDX-License-Identifier: MIT
// The simulated world: open floor as a union of axis-aligned corridor rectangles, the
// look of its surfaces, and the robot's start pose (issue #4, docs/worlds.md).
//
// World coordinates (metres, seen from above): +z is the robot's start heading, +x is to the
// right of it; yaw_deg is the heading, positive turning right (clockwise seen from above), so
// yaw 0 looks along +z and yaw 90 along +x. The direction of yaw is (sin yaw, cos yaw) in (x, z).
#pragma once

#include <string>
#include <vector>

namespace lrnav::sim {

// One corridor: open floor x0 <= x <= x1, z0 <= z <= z1. Overlapping rectangles join.
struct Rect {
  double x0 = 0.0, z0 = 0.0, x1 = 0.0, z1 = 0.0;
  int line = 0;  // line of its [[corridor]] in the world file (0 = built in)

  double width_x() const { return x1 - x0; }
  double length_z() const { return z1 - z0; }
  double area() const { return width_x() * length_z(); }
  bool contains(double x, double z) const { return x >= x0 && x <= x1 && z >= z0 && z <= z1; }
  // The corridor runs along z when it is at least as long in z as it is wide in x.
  bool along_z() const { return length_z() >= width_x(); }
};

struct Pose {
  double x_m = 0.0;
  double z_m = 0.0;
  double yaw_deg = 0.0;  // positive = turned right of +z
};

// Surface brightness is a reflectance in [0, 1]; lights are emissive, relative to a white
// wall under the ambient light. Spacings of 0 switch lights or doors off.
struct WorldStyle {
  double wall = 0.80;
  double floor = 0.60;
  double ceiling = 0.45;
  double end_wall = 0.70;       // short walls closing a corridor
  double door = 0.65;
  double light = 1.25;          // ceiling light panels
  double light_spacing_m = 3.2;
  double light_rows = 1;        // 1: on the centre line; 2: two rows a quarter width either side
  double door_spacing_m = 4.5;
  double ceiling_height_m = 2.7;
  double obstacle = 0.35;       // boxes
  double person = 0.30;         // people's upper half (the lower half is 60 % of it)
};

// A box standing on the floor (issue #10): x0 <= x <= x1, z0 <= z <= z1, height metres tall.
struct Box {
  double x0 = 0.0, z0 = 0.0, x1 = 0.0, z1 = 0.0, height = 0.5;
  int line = 0;
};

struct PathPoint {
  double x = 0.0, z = 0.0;
};

// A person: a cylinder of radius 0.25 m (1.70 m tall) walking the closed polyline `path`
// (last point back to the first) at `speed`; a person waits while the next step would come
// closer than 0.3 m to the robot, as people do, and after 30 s of waiting turns back.
struct Person {
  std::vector<PathPoint> path;
  double speed_mps = 1.0;
  double radius_m = 0.25;
  double height_m = 1.70;
  int line = 0;
};

struct World {
  std::string name;             // file name or "built-in"
  Pose start{};
  WorldStyle style{};
  std::vector<Rect> corridors;
  std::vector<Box> obstacles;
  std::vector<Person> people;
  int robot_line = 0;           // lines of [robot] and [style] in the world file (0 = none)
  int style_line = 0;
};

// The built-in floor plan of `lrnav sim` without --world: seven corridors with L, T and X
// junctions and a dead end (see docs/worlds.md for its map).
World default_world();

// Semantic checks shared by the parser and the built-in world: at least one corridor, no
// rectangle narrower than the robot, the robot's footprint on the floor, style values in
// range. On failure returns false and sets `line` (0 if none) and `reason`.
bool validate_world(const World& w, int& line, std::string& reason);

}  // namespace lrnav::sim
