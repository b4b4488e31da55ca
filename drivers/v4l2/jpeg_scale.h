// SPDX-License-Identifier: MIT
// The DCT scaling factor for decoding an MJPEG frame: the smallest of the decoder's factors
// whose output is still at least the frame size (640x480 -> 1/8 -> 80x60 for a 32x24 frame),
// so the decoder runs only the DC part of each block's inverse DCT.
#pragma once

#include "core/status.h"

namespace lrnav::v4l2 {

struct ScaleFactor {
  int num = 1;
  int den = 1;
};

// Size of dimension d scaled by f, rounded up (TurboJPEG's TJSCALED).
constexpr int scaled(int d, ScaleFactor f) { return (d * f.num + f.den - 1) / f.den; }

// Chooses among factors[0..n). Errc::invalid_argument for an image smaller than the minimum
// or an empty list.
Result<ScaleFactor> choose_jpeg_scale(const ScaleFactor* factors, int n, int width, int height, int min_width,
                                      int min_height);

}  // namespace lrnav::v4l2
