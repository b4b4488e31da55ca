// SPDX-License-Identifier: MIT
// Input frames for the benchmarks: two consecutive 160x120 renders of a drive (about 6 m from
// the end wall) from the shared data set, or a synthetic texture when it is absent.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

#include "core/decimate.h"
#include "core/frame.h"

namespace lrnav::bench {

struct SourceImage {
  static constexpr int kW = 160, kH = 120;
  std::array<uint8_t, kW * kH> px{};
  GreyView view() const { return GreyView{px.data(), kW, kH, kW, 1}; }
};

inline bool read_pgm160(const std::string& path, SourceImage& out) {
  std::ifstream f(path, std::ios::binary);
  std::string magic;
  int w = 0, h = 0, maxv = 0;
  if (!(f >> magic >> w >> h >> maxv) || magic != "P5" || w != SourceImage::kW || h != SourceImage::kH || maxv != 255)
    return false;
  f.get();
  f.read(reinterpret_cast<char*>(out.px.data()), static_cast<std::streamsize>(out.px.size()));
  return static_cast<bool>(f);
}

// Frame k of drive_00c (k = 100: 6 m from the end), or a synthetic expanding texture.
inline SourceImage source_image(int k) {
  SourceImage s;
  char name[64];
  std::snprintf(name, sizeof name, "/datasets/corridor-renders/drive_00c/frame_%04d.pgm", k);
  if (read_pgm160(std::string(LRNAV_SHARED_DIR) + name, s)) return s;
  const double scale = 1.0 + 0.01 * (k - 100);
  for (int j = 0; j < SourceImage::kH; ++j)
    for (int i = 0; i < SourceImage::kW; ++i) {
      const double u = (i - 79.5) / (5.0 * scale), v = (j - 59.5) / (5.0 * scale);
      const double val = 128 + 60 * std::sin(0.55 * u + 0.9) * std::cos(0.45 * v) + 30 * std::sin(0.31 * u - 0.37 * v);
      s.px[static_cast<size_t>(j * SourceImage::kW + i)] = static_cast<uint8_t>(std::lround(val));
    }
  return s;
}

inline Frame32 frame32(int k) {
  Frame32 f;
  (void)decimate(source_image(k).view(), DecimateMode::pick, f);
  return f;
}

}  // namespace lrnav::bench
