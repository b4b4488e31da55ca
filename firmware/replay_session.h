// SPDX-License-Identifier: MIT
// Offline perception over a folder of images, shared by `lrnav replay`, `eval` and
// `calibrate`: reads the files in name order, decimates them to NavFrames, runs
// Perception over them at the given frame rate and speed, and keeps one record per file.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "core/calibration.h"
#include "core/decimate.h"
#include "core/perception.h"

namespace lrnav::fw {

using NavPerception = Perception<NavFrame::kWidth, NavFrame::kHeight>;

struct ReplayOptions {
  PerceptionConfig perception{};
  Calibration calibration = default_calibration();
  double fps = 4.0;
  double speed_mps = 0.4;
  // Area averaging by default: the end-wall time-to-collision needs it (picked pixels alias),
  // and the heading measures lose almost nothing (docs/accuracy.md).
  DecimateMode mode = DecimateMode::area;
  bool quiet = false;  // do not print bad files on stderr
};

struct FrameRecord {
  std::string file;        // base name
  bool read_ok = false;    // the file was read and decoded
  PerceptionOutput out{};
  double proc_us = 0.0;    // time spent in Perception::process
};


// The decoded frames of a folder, in name order; ok[k] false for a file that failed (its
// message printed on stderr unless quiet).
struct LoadedDir {
  std::vector<std::string> files;  // base names
  std::vector<NavFrame> frames;
  std::vector<bool> ok;
};
Status load_dir(const std::string& dir, DecimateMode mode, bool quiet, LoadedDir& out, std::string& error);

// Runs perception over loaded frames (frame k at k / fps seconds).
Status replay_frames(const LoadedDir& d, const ReplayOptions& opt, std::vector<FrameRecord>& records,
                     std::string& error);

// Errc::io (missing folder) or not_supported (no image files) with a message in error.
// Unreadable files give one stderr line each and a record with read_ok = false.
Status replay_dir(const std::string& dir, const ReplayOptions& opt, std::vector<FrameRecord>& records,
                  std::string& error);

// Reads and parses a calibration file on top of the defaults. Message "FILE:LINE: what".
bool load_calibration(const std::string& path, Calibration& cal, std::string& error);

// CSV of `lrnav replay` (issue 2): header and one row per frame; empty cells for invalid values.
void write_replay_header(std::FILE* f);
void write_replay_row(std::FILE* f, size_t frame, const FrameRecord& r);

}  // namespace lrnav::fw
