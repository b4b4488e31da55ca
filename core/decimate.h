// SPDX-License-Identifier: MIT
// Reduction of a source image to a fixed-size frame.
//  - pick: each output pixel is one source pixel, the one nearest the centre of its
//    footprint, with no smoothing (the dissertation's choice, section 1.4). Output
//    column c samples source column floor((c + 0.5) * w / W), so a 160-pixel image
//    gives 5c + 2, as in the render set's README.
//  - area: each output pixel is the rounded mean of its footprint (box filter).
#pragma once

#include "core/frame.h"
#include "core/status.h"

namespace lrnav {

enum class DecimateMode : uint8_t { pick, area };

// Fails (invalid_argument) when the source is invalid or smaller than the frame.
template <int W, int H>
Status decimate(const GreyView& src, DecimateMode mode, Frame<W, H>& out);

// Colour to grey: ITU-R BT.601 luma with integer weights (77, 150, 29) / 256.
constexpr uint8_t rgb_to_grey(uint8_t r, uint8_t g, uint8_t b) {
  return static_cast<uint8_t>((77u * r + 150u * g + 29u * b + 128u) >> 8);
}

}  // namespace lrnav
