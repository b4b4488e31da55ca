// SPDX-License-Identifier: MIT
#include "tests/v4l2/jpeg_test_data.h"

#include <turbojpeg.h>

#include <stdexcept>

namespace lrnav::v4l2::testing {

std::vector<uint8_t> make_grey(int width, int height, int (*pattern)(int, int)) {
  std::vector<uint8_t> img(static_cast<size_t>(width) * height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      int v = pattern(x, y);
      img[static_cast<size_t>(y) * width + x] = static_cast<uint8_t>(v < 0 ? 0 : (v > 255 ? 255 : v));
    }
  return img;
}

std::vector<uint8_t> compress_jpeg(const std::vector<uint8_t>& grey, int width, int height, int quality,
                                   bool as_colour) {
  tjhandle h = tjInitCompress();
  if (!h) throw std::runtime_error("tjInitCompress failed");
  unsigned char* out = nullptr;
  unsigned long size = 0;
  int rc;
  if (as_colour) {
    std::vector<uint8_t> rgb(grey.size() * 3);
    for (size_t i = 0; i < grey.size(); ++i) rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = grey[i];
    rc = tjCompress2(h, rgb.data(), width, width * 3, height, TJPF_RGB, &out, &size, TJSAMP_422, quality, 0);
  } else {
    rc = tjCompress2(h, grey.data(), width, width, height, TJPF_GRAY, &out, &size, TJSAMP_GRAY, quality, 0);
  }
  if (rc != 0) {
    tjDestroy(h);
    throw std::runtime_error(tjGetErrorStr2(h));
  }
  std::vector<uint8_t> jpeg(out, out + size);
  tjFree(out);
  tjDestroy(h);
  return jpeg;
}

}  // namespace lrnav::v4l2::testing
