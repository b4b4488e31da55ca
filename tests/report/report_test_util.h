// SPDX-License-Identifier: MIT
// Helpers for the report tests: temporary folders, running lrnav, synthetic frames.
#pragma once

#include <string>

#include "tests/support/command.h"

namespace lrnav::report::test {

// A fresh folder under /tmp, removed by the destructor.
class TempDir {
 public:
  explicit TempDir(const char* tag);
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  std::string operator/(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

using RunResult = lrnav::test::CommandResult;
// Runs a shell command line, capturing its standard output and error.
RunResult run(const std::string& cmd);
// Runs `lrnav <args>` (LRNAV_LRNAV_CMD, emulator-aware), standard output and error.
RunResult lrnav(const std::string& args);

std::string read_text(const std::string& path);
void write_text(const std::string& path, const std::string& text);
size_t count(const std::string& hay, const std::string& needle);

// Writes n 160x120 P5 frames frame_NNNN.pgm of a synthetic corridor (bright ceiling strip,
// darker walls, a floor) whose vanishing point moves with the frame number.
void write_corridor_frames(const std::string& dir, int n);

}  // namespace lrnav::report::test
