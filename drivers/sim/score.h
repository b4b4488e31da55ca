// SPDX-License-Identifier: MIT
// Scoring of a simulated run from the true path (never seen by the controller):
//  - coverage: the fraction of the corridor floor area within radius_m (1 m) of the path of
//    the footprint centre, on a grid of cell_m cells (a cell counts when its centre is on the
//    floor; it is visited when its centre comes within radius_m of the path). Distances are
//    straight lines, so in worlds whose corridors are less than 1 m apart a path could cover
//    floor through a wall; the worlds shipped here keep corridors further apart.
//  - minimum clearance between the footprint and the walls, distance driven,
//  - corridors visited: corridors with at least half of their own floor covered.
#pragma once

#include <cstdint>
#include <vector>

#include "drivers/sim/wall_map.h"

namespace lrnav::sim {

struct ScoreParams {
  double cell_m = 0.1;
  double radius_m = 1.0;
  double corridor_visited_fraction = 0.5;
};

class Scorer {
 public:
  // Keeps a reference to the map.
  void init(const WallMap& map, const ScoreParams& params = {});
  // One observation of the true footprint (per control tick or more often).
  void observe(const Footprint& f);

  double coverage() const;
  double corridor_coverage(int corridor) const;
  int corridors_visited() const;
  double min_clearance_m() const { return min_clearance_; }
  double last_clearance_m() const { return last_clearance_; }
  double distance_m() const { return distance_; }
  int floor_cells() const { return floor_cells_; }

 private:
  void mark(double x, double z);
  const WallMap* map_ = nullptr;
  ScoreParams p_{};
  int gw_ = 0, gh_ = 0;
  double ox_ = 0, oz_ = 0;
  std::vector<uint8_t> cell_;  // 0 wall, 1 floor, 2 floor visited
  int floor_cells_ = 0, visited_cells_ = 0;
  bool have_last_ = false;
  double last_x_ = 0, last_z_ = 0, mark_x_ = 0, mark_z_ = 0;
  double distance_ = 0.0;
  double min_clearance_ = 1e9, last_clearance_ = 0.0;
};

}  // namespace lrnav::sim
