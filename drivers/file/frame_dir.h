// SPDX-License-Identifier: MIT
// The image files of a replay folder: DIR/*.pgm, *.ppm, *.jpg, *.jpeg (extension case
// ignored), regular files only, in byte-wise name order (frame_0000.pgm, frame_0001.pgm, ...).
#pragma once

#include <string>
#include <vector>

#include "core/status.h"

namespace lrnav::drv {

bool is_frame_file_name(const std::string& name);

// Fills paths with DIR/<name> of every frame file. Errc::io (with errno) naming the folder
// when it cannot be opened or is not a folder; an empty list is not an error here.
Status list_frame_files(const std::string& dir, std::vector<std::string>& paths, std::string& error);

}  // namespace lrnav::drv
