// SPDX-License-Identifier: MIT
// Frames for the report's strip: a PGM (P5, maxval <= 255) or JPEG file (TurboJPEG,
// decoded to grey) reduced to the 32x24 frame the robot sees, by the same pixel picking
// as the perception (core/decimate.h), so the overlay columns land on the right pixels.
#pragma once

#include <string>
#include <vector>

#include "core/frame.h"

namespace lrnav::report {

// False with `error` naming what was wrong.
bool load_frame32(const std::string& path, Frame32& out, std::string& error);

// DIR/*.pgm and DIR/*.jpg (and .jpeg) in name order, as `lrnav replay` reads them.
std::vector<std::string> list_frames(const std::string& dir);

}  // namespace lrnav::report
