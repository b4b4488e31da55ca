// SPDX-License-Identifier: MIT
// Loading the inputs of `lrnav junction`: the frames of a 360-degree rotation (one entropy
// value per frame of the 32x24 pick-decimated frame) and a panoramic strip
// (column-window entropy, core/strip_entropy.h). Also used by the accuracy tests.
// Images are read with drivers/file (PGM, PPM, JPEG).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/frame.h"
#include "core/junction_classifier.h"
#include "core/strip_entropy.h"

namespace lrnav::fw {

// Frame files (drivers/file/frame_dir.h) of a folder in name order; false when the folder
// cannot be read or holds none.
bool list_frames(const std::string& dir, std::vector<std::string>& files, std::string& err);

// opening: core/opening_entropy.h (the default); grey: 256-bin grey-level entropy of the
// whole frame (the dissertation's plain image entropy, kept for comparison).
enum class FrameMeasure { opening, grey };

// Entropy (bits) of one source image decimated to the navigation frame.
bool frame_entropy(const GreyView& src, FrameMeasure o, float& out, std::string& err);

// One entropy value per frame of DIR, in name order.
bool sweep_entropy(const std::string& dir, FrameMeasure o, std::vector<float>& entropy,
                   std::string& err);

struct PanoramaOptions {
  int decimate = 2;          // keep every n-th column and row of the strip
  double window_deg = 14.0;  // azimuth window whose entropy each column gets
  StripMeasure measure = StripMeasure::gradient;
};

// Column-window entropy of a panoramic strip (one value per column after decimation);
// the azimuth of column c is strip_column_azimuth_deg(c, entropy.size()).
bool panorama_entropy(const std::string& file, const PanoramaOptions& o, std::vector<float>& entropy,
                      std::string& err);

// Classification of a panorama: runs classify_junction on the column entropy and turns the
// directions into degrees clockwise from the strip's heading.
bool classify_panorama(const std::string& file, const PanoramaOptions& o, const JunctionParams& p,
                       JunctionResult& r, std::string& err);

}  // namespace lrnav::fw
