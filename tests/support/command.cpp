// SPDX-License-Identifier: MIT
#include "tests/support/command.h"

#include <sys/wait.h>

#include <cstdio>

namespace lrnav::test {

CommandResult run_command(const std::string& cmd) {
  CommandResult r;
  std::FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  while (const size_t n = std::fread(buf, 1, sizeof buf, p)) r.out.append(buf, n);
  const int st = ::pclose(p);
  r.status = (st != -1 && WIFEXITED(st)) ? WEXITSTATUS(st) : -1;
  return r;
}

CommandResult run_lrnav(const std::string& args) { return run_command(std::string(LRNAV_LRNAV_CMD) + " " + args); }

}  // namespace lrnav::test
