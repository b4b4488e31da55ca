// SPDX-License-Identifier: MIT
// lrnav: the one executable. Dispatches to a subcommand.
#include <cstdio>
#include <cstring>

#include "firmware/commands.h"

namespace {

struct Command {
  const char* name;
  int (*run)(int, char**);
  const char* summary;
};

constexpr Command kCommands[] = {
    {"sim", lrnav::fw::cmd_sim, "closed-loop exploration in the simulated world (the main job)"},
    {"run", lrnav::fw::cmd_run, "the controller on the robot: camera, base, perception, explorer"},
    {"replay", lrnav::fw::cmd_replay, "offline perception over an image sequence, one CSV row per frame"},
    {"eval", lrnav::fw::cmd_eval, "replay labelled sequences and score them against truth.csv"},
    {"calibrate", lrnav::fw::cmd_calibrate, "fit the measures' linear models from labelled sequences"},
    {"junction", lrnav::fw::cmd_junction, "classify a junction from a 360-degree rotation or a panorama"},
    {"record", lrnav::fw::cmd_record, "record frames from a V4L2 camera into a replayable folder"},
    {"camera", lrnav::fw::cmd_camera, "list what a V4L2 camera offers and what the driver would pick"},
    {"base", lrnav::fw::cmd_base, "move the base a set distance or angle to check the wiring"},
    {"check-config", lrnav::fw::cmd_check_config, "validate a configuration file and print effective values"},
    {"bench", lrnav::fw::cmd_bench, "per-stage CPU cost of the per-frame path"},
    {"report", lrnav::fw::cmd_report, "a self-contained HTML report of a log"},
    {"log", lrnav::fw::cmd_log, "print a flight-recorder file as CSV"},
};

void usage() {
  std::fprintf(stderr, "usage: lrnav COMMAND [options]   ('lrnav COMMAND --help' for its options)\n\ncommands:\n");
  for (const Command& c : kCommands) std::fprintf(stderr, "  %-13s %s\n", c.name, c.summary);
}

}  // namespace

namespace lrnav::fw {
int not_available(const char* command, int issue) {
  std::fprintf(stderr, "lrnav %s: not available in this build yet (issue #%d)\n", command, issue);
  return 2;
}
}  // namespace lrnav::fw

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
    usage();
    return argc < 2 ? 2 : 0;
  }
  if (std::strcmp(argv[1], "--version") == 0) {
    std::printf("lrnav %s\n", LRNAV_VERSION);
    return 0;
  }
  for (const Command& c : kCommands) {
    if (std::strcmp(argv[1], c.name) == 0) return c.run(argc, argv);
  }
  std::fprintf(stderr, "lrnav: unknown command '%s'\n\n", argv[1]);
  usage();
  return 2;
}
