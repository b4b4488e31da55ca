// SPDX-License-Identifier: MIT
// Reading grey images from files: binary and ASCII PGM (P5, P2; 8- or 16-bit), binary PPM
// (P6, converted to grey with BT.601 luma) and JPEG through libjpeg-turbo's TurboJPEG API.
// A JPEG is decoded at the largest DCT scaling (the smallest scaled size) that is still at
// least min_width x min_height, straight to grey (TJPF_GRAY), so a 640x480 JPEG for a 32x24
// frame is decoded at 1/8 scale (80x60). Every problem is reported as one line that names
// the file and what is wrong (truncated, bad header, bad maxval, too small, ...).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/decimate.h"
#include "core/frame.h"
#include "core/status.h"

namespace lrnav::drv {

struct GreyImage {
  std::vector<uint8_t> px;  // row-major, width * height
  int width = 0;
  int height = 0;
  GreyView view() const { return GreyView{px.data(), width, height, width, 1}; }
};

// Largest image side accepted (a corrupt header must not make us allocate gigabytes).
inline constexpr int kMaxImageSide = 16384;

// Decoding from memory; name is used in messages only. min_width/min_height: the image must
// be at least this large (and a JPEG is decoded at the smallest DCT scale that is).
Status decode_pnm(const uint8_t* data, size_t size, const std::string& name, int min_width, int min_height,
                  GreyImage& out, std::string& error);
Status decode_jpeg(const uint8_t* data, size_t size, const std::string& name, int min_width, int min_height,
                   GreyImage& out, std::string& error);

// Reads a whole file (binary). Errc::io with errno on failure.
Status read_file_bytes(const std::string& path, std::vector<uint8_t>& out, std::string& error);

// Reads a whole text file, for configuration and calibration files.
Status read_text_file(const std::string& path, std::string& out, std::string& error);

// Reads an image, choosing the decoder by its content (PNM magic 'P', JPEG SOI 0xFFD8).
Status read_image(const std::string& path, int min_width, int min_height, GreyImage& out, std::string& error);

// Reads an image and decimates it to a frame.
template <int W, int H>
Status load_frame(const std::string& path, DecimateMode mode, Frame<W, H>& out, std::string& error) {
  GreyImage img;
  if (Status s = read_image(path, W, H, img, error); !s.ok()) return s;
  if (Status s = decimate(img.view(), mode, out); !s.ok()) {
    error = path + ": cannot decimate " + std::to_string(img.width) + "x" + std::to_string(img.height) +
            " to " + std::to_string(W) + "x" + std::to_string(H);
    return s;
  }
  return {};
}

}  // namespace lrnav::drv
