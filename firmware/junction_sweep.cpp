// SPDX-License-Identifier: MIT
#include "firmware/junction_sweep.h"

#include <algorithm>
#include <cmath>

#include "core/decimate.h"
#include "core/histogram.h"
#include "core/opening_entropy.h"
#include "core/strip_entropy.h"
#include "drivers/file/frame_dir.h"
#include "drivers/file/image_file.h"

namespace lrnav::fw {
bool list_frames(const std::string& dir, std::vector<std::string>& files, std::string& err) {
  if (!drv::list_frame_files(dir, files, err).ok()) return false;
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    err = dir + ": no frames (*.pgm, *.ppm, *.jpg) in the folder";
    return false;
  }
  return true;
}

bool frame_entropy(const GreyView& src, FrameMeasure m, float& out, std::string& err) {
  NavFrame f;
  if (!decimate(src, DecimateMode::pick, f)) {
    err = "image smaller than the " + std::to_string(NavFrame::kWidth) + "x" + std::to_string(NavFrame::kHeight) +
          " frame";
    return false;
  }
  if (m == FrameMeasure::opening) {
    out = opening_entropy(f);
  } else {
    Histogram<256> h;
    for (uint8_t v : f.px) h.add(v);
    out = entropy_bits(h);
  }
  return true;
}

bool sweep_entropy(const std::string& dir, FrameMeasure o, std::vector<float>& entropy,
                   std::string& err) {
  std::vector<std::string> files;
  if (!list_frames(dir, files, err)) return false;
  entropy.clear();
  drv::GreyImage img;
  for (const std::string& file : files) {
    if (!drv::read_image(file, NavFrame::kWidth, NavFrame::kHeight, img, err).ok()) return false;
    float h = 0;
    if (!frame_entropy(img.view(), o, h, err)) {
      err = file + ": " + err;
      return false;
    }
    entropy.push_back(h);
  }
  return true;
}

bool panorama_entropy(const std::string& file, const PanoramaOptions& o, std::vector<float>& entropy,
                      std::string& err) {
  drv::GreyImage img;
  if (!drv::read_image(file, 12, 3, img, err).ok()) return false;
  // Pick every decimate-th pixel: a 360x60 strip at 2 gives 2 degrees per column, about the
  // angular resolution of the 32x24 forward frame (1.75 degrees).
  const int d = o.decimate;
  GreyView v{img.px.data(), img.width / d, img.height / d, img.width * d, d};
  if (d < 1 || v.width < 12 || v.width > kMaxStripColumns || v.height < 3) {
    err = file + ": a panoramic strip must give 12 to " + std::to_string(kMaxStripColumns) +
          " columns and 3 rows after decimation by " + std::to_string(d) + ", not " + std::to_string(v.width) + "x" +
          std::to_string(v.height);
    return false;
  }
  const int cols = std::max(1, static_cast<int>(std::lround(o.window_deg * v.width / 360.0)));
  if (cols > v.width || static_cast<long>(cols) * v.height > 65535) {
    err = file + ": a column window of " + std::to_string(o.window_deg) + " degrees does not fit the strip";
    return false;
  }
  entropy.assign(static_cast<size_t>(v.width), 0.0f);
  if (!strip_column_entropy(v, cols, o.measure, entropy.data(), v.width)) {
    err = file + ": column entropy failed";
    return false;
  }
  return true;
}

bool classify_panorama(const std::string& file, const PanoramaOptions& o, const JunctionParams& p,
                       JunctionResult& r, std::string& err) {
  std::vector<float> e;
  if (!panorama_entropy(file, o, e, err)) return false;
  const int n = static_cast<int>(e.size());
  const float step = 360.0f / static_cast<float>(n);
  if (!classify_junction(e.data(), n, step, p, r)) {
    err = file + ": " + junction_fault_text(r.fault);
    return false;
  }
  // Sample k is column k, which looks at strip_column_azimuth_deg(k) = k*step + step/2 - 180.
  const float offset = 0.5f * step - 180.0f;
  auto shift = [&](float& a) {
    a = std::fmod(a + offset + 720.0f, 360.0f);
  };
  for (int i = 0; i < r.n_open; ++i) shift(r.open_deg[static_cast<size_t>(i)]);
  for (int i = 0; i < r.n_peaks; ++i) {
    JunctionPeak& pk = r.peaks[static_cast<size_t>(i)];
    shift(pk.deg);
    shift(pk.mu_deg);
    shift(pk.left_valley_deg);
    shift(pk.right_valley_deg);
  }
  std::sort(r.open_deg.begin(), r.open_deg.begin() + r.n_open);
  return true;
}

}  // namespace lrnav::fw
