// SPDX-License-Identifier: MIT
// The world's obstacles at simulated time t (issue #10): boxes standing on the floor and
// people walking their looping paths. Queries for the renderer (ray cast), the base (footprint
// clearance, contact) and the simulated sonars; all allocation-free after init().
// Simulator side only: the controller never sees this object.
#pragma once

#include <cstdint>
#include <vector>

#include "drivers/sim/wall_map.h"
#include "drivers/sim/world.h"

namespace lrnav::sim {

enum class ObstacleKind : uint8_t { none, box, person };

struct ObstacleHit {
  float t = 0.0f;           // distance along the unit ray
  ObstacleKind kind = ObstacleKind::none;
  int index = -1;
  float height = 0.0f;      // of what was hit
  bool x_face = false;      // box: the face is perpendicular to x (for shading)
};

class Obstacles {
 public:
  // Keeps no reference to the world.
  void init(const World& world);
  bool empty() const { return boxes_.empty() && people_.empty(); }

  // Walks the people by dt seconds; a person does not step closer than the personal distance
  // to the robot's footprint `robot` (waits instead).
  void advance(double dt_s, const Footprint& robot);

  // Nearest obstacle along the unit ray from (ox, oz), hits closer than 1 mm ignored.
  ObstacleHit cast(float ox, float oz, float dx, float dz) const;
  // Distance between the footprint and the nearest obstacle (0 on contact); a large value
  // when there are none.
  double clearance(const Footprint& f) const;
  int people() const { return static_cast<int>(people_.size()); }
  void person_position(int i, double& x, double& z) const;

  static constexpr double kPersonalDistanceM = 0.30;
  // A person who has waited this long for the robot turns back along their path (a robot
  // parked in their way, a dead-end room: people do not wait for ever).
  static constexpr double kPatienceS = 30.0;
  static constexpr double kNone = 1e9;

 private:
  struct Walker {
    Person spec;
    double length = 0.0;   // of the closed path
    double s = 0.0;        // distance walked along it (mod length)
    double x = 0.0, z = 0.0;
    double dir = 1.0;      // +1 along the path, -1 back (after waiting kPatienceS)
    double waited_s = 0.0; // waiting for the robot without a break
  };
  static void locate(Walker& w, double s, double& x, double& z);
  std::vector<Box> boxes_;
  std::vector<Walker> people_;
};

}  // namespace lrnav::sim
