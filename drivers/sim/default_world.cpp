// SPDX-License-Identifier: MIT
// The built-in floor plan (docs/worlds.md has its map). Seven corridors, two loops:
//   C1 spine x -1..1, z -2..30     dead end 2 m behind the start, L with C3 at its top
//   C2 cross z 12..14, x -14..14   X with C1, T with C4 (east) and C5 (west)
//   C3 top   z 28..30, x -1..14    L with C1 and with C4
//   C4 east  x 12..14.4, z 5..30   T with C2, dead end at z 5 (2.4 m wide)
//   C5 west  x -14..-12, z 3..26   T with C2, L with C6 and with C7
//   C6 stub  z 24..26, x -14..-5   dead end at x -5
//   C7 south z 3..5, x -14..1      T with C1, L with C5
#include "drivers/sim/world.h"

namespace lrnav::sim {

World default_world() {
  World w;
  w.name = "built-in";
  w.start = Pose{0.0, 0.0, 0.0};
  w.corridors = {
      Rect{-1.0, -2.0, 1.0, 30.0, 0},   Rect{-14.0, 12.0, 14.0, 14.0, 0},
      Rect{-1.0, 28.0, 14.0, 30.0, 0},  Rect{12.0, 5.0, 14.4, 30.0, 0},
      Rect{-14.0, 3.0, -12.0, 26.0, 0}, Rect{-14.0, 24.0, -5.0, 26.0, 0},
      Rect{-14.0, 3.0, 1.0, 5.0, 0},
  };
  return w;
}

}  // namespace lrnav::sim
