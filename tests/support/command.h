// SPDX-License-Identifier: MIT
// Running a shell command from a test and collecting what it prints: the one helper the CLI
// tests (lrnav base, lrnav sim --serve-p3at, lrnav report, lrnav log, lrnav run) share.
#pragma once

#include <string>

namespace lrnav::test {

struct CommandResult {
  int status = -1;  // the exit code; -1 when the command could not start or did not exit normally
  std::string out;  // its standard output (add "2>&1" to the command for standard error too)
};

// Runs `cmd` through /bin/sh and waits for it.
CommandResult run_command(const std::string& cmd);

// The `lrnav` of this build tree (LRNAV_LRNAV_CMD: with the emulator in a cross build) with
// `args`, which may end with a redirection such as "2>&1" or "2>/dev/null".
CommandResult run_lrnav(const std::string& args);

}  // namespace lrnav::test
