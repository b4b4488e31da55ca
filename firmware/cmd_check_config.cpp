// SPDX-License-Identifier: MIT
// lrnav check-config FILE: validates a configuration and prints every key's effective value.
#include <cstdio>

#include "firmware/args.h"
#include "firmware/commands.h"
#include "firmware/config.h"

namespace lrnav::fw {

int cmd_check_config(int argc, char** argv) {
  Args a("check-config", "FILE");
  if (!a.parse(argc, argv)) return a.help_requested() ? 0 : 2;
  if (a.positional().size() != 1) {
    std::fprintf(stderr, "lrnav check-config: want exactly one configuration file\n");
    a.print_usage();
    return 2;
  }
  const std::string& path = a.positional()[0];
  Config cfg;
  std::vector<ConfigError> errors;
  if (!load_config_file(path, cfg, errors)) {
    for (const ConfigError& e : errors) std::fprintf(stderr, "%s\n", format_error(path, e).c_str());
    std::fprintf(stderr, "lrnav check-config: %s is not valid (%zu error%s); nothing will move with it\n", path.c_str(),
                 errors.size(), errors.size() == 1 ? "" : "s");
    return 2;
  }
  std::printf("# %s is valid; effective values (defaults included):\n%s", path.c_str(), dump_effective(cfg).c_str());
  return 0;
}

}  // namespace lrnav::fw
