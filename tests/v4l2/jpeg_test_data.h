// SPDX-License-Identifier: MIT
// MJPEG test frames made with TurboJPEG's own compressor.
#pragma once

#include <cstdint>
#include <vector>

namespace lrnav::v4l2::testing {

// A width x height grey image: value(x, y) = pattern(x, y).
std::vector<uint8_t> make_grey(int width, int height, int (*pattern)(int x, int y));

// JPEG of a grey image, encoded as colour (YCbCr 4:2:2, as webcams send) or as grey.
std::vector<uint8_t> compress_jpeg(const std::vector<uint8_t>& grey, int width, int height, int quality,
                                   bool as_colour = true);

}  // namespace lrnav::v4l2::testing
