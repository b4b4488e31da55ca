// SPDX-License-Identifier: MIT
// Tuning tool (not a test): explore_loop [WORLD.toml|builtin] [minutes] [seed] [-v] [-lat]
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "drivers/sim/world_toml.h"
#include "tests/explore/sim_loop.h"

int main(int argc, char** argv) {
  lrnav::sim::World w = lrnav::sim::default_world();
  lrnav::test::LoopOptions o;
  int pos = 0;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "-v") == 0) { o.verbose = true; continue; }
    if (std::strcmp(argv[i], "-lat") == 0) { o.lateral = true; continue; }
    if (std::strcmp(argv[i], "-real") == 0) { o.truth_perception = false; continue; }
    if (std::strcmp(argv[i], "-trace") == 0 && i + 1 < argc) { o.trace_csv = argv[++i]; continue; }
    if (pos == 0 && std::strcmp(argv[i], "builtin") != 0) {
      std::string err;
      if (!lrnav::sim::load_world_file(argv[i], w, err)) { std::fprintf(stderr, "%s\n", err.c_str()); return 2; }
    }
    if (pos == 1) o.minutes = std::atof(argv[i]);
    if (pos == 2) o.seed = std::strtoull(argv[i], nullptr, 10);
    ++pos;
  }
  const auto r = lrnav::test::run_loop(w, o);
  if (!r.error.empty()) { std::fprintf(stderr, "%s\n", r.error.c_str()); return 2; }
  std::printf("%s: %.1f min coverage=%.3f min_clear=%.3f dist=%.1f coll=%u corridors=%d/%d ends=%u turns=%u dead=%u rec=%u scans=%u gated=%u\n",
              w.name.c_str(), r.sim_s / 60.0, r.coverage, r.min_clearance_m, r.distance_m, r.collisions,
              r.corridors_visited, r.corridors, r.ends, r.turns, r.dead_ends, r.recoveries, r.scans, r.gated_ticks);
  std::printf("%s", r.events.c_str());
  return 0;
}
