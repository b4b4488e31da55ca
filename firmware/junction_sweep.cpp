// SPDX-License-Identifier: MIT
#include "firmware/junction_sweep.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "core/decimate.h"
#include "core/histogram.h"
#include "core/opening_entropy.h"
#include "core/strip_entropy.h"

namespace lrnav::fw {
namespace {

// Next header token of a PNM file, skipping white space and # comments.
bool pnm_token(const std::string& s, size_t& pos, long& value) {
  while (pos < s.size()) {
    if (s[pos] == '#') {
      while (pos < s.size() && s[pos] != '\n') ++pos;
    } else if (std::isspace(static_cast<unsigned char>(s[pos]))) {
      ++pos;
    } else {
      break;
    }
  }
  if (pos >= s.size() || !std::isdigit(static_cast<unsigned char>(s[pos]))) return false;
  value = 0;
  while (pos < s.size() && std::isdigit(static_cast<unsigned char>(s[pos]))) {
    value = value * 10 + (s[pos] - '0');
    if (value > 1000000) return false;
    ++pos;
  }
  return true;
}

std::string lower_ext(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  for (char& ch : e) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return e;
}

}  // namespace

bool read_pgm(const std::string& path, GreyImage& img, std::string& err) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    err = path + ": cannot open";
    return false;
  }
  const std::string s((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (s.size() < 2 || s[0] != 'P' || s[1] != '5') {
    err = path + ": not a binary PGM (P5) file";
    return false;
  }
  size_t pos = 2;
  long w = 0, h = 0, maxval = 0;
  if (!pnm_token(s, pos, w) || !pnm_token(s, pos, h) || !pnm_token(s, pos, maxval) || pos >= s.size() ||
      !std::isspace(static_cast<unsigned char>(s[pos]))) {
    err = path + ": malformed PGM header";
    return false;
  }
  ++pos;
  if (w <= 0 || h <= 0 || w > 16384 || h > 16384) {
    err = path + ": PGM size " + std::to_string(w) + "x" + std::to_string(h) + " out of range";
    return false;
  }
  if (maxval <= 0 || maxval > 255) {
    err = path + ": PGM maxval " + std::to_string(maxval) + " (only 8-bit PGM is read)";
    return false;
  }
  const size_t need = static_cast<size_t>(w) * static_cast<size_t>(h);
  if (s.size() - pos < need) {
    err = path + ": PGM truncated (" + std::to_string(s.size() - pos) + " of " + std::to_string(need) + " bytes)";
    return false;
  }
  img.width = static_cast<int>(w);
  img.height = static_cast<int>(h);
  img.px.assign(s.begin() + static_cast<std::ptrdiff_t>(pos), s.begin() + static_cast<std::ptrdiff_t>(pos + need));
  return true;
}

bool list_frames(const std::string& dir, std::vector<std::string>& files, std::string& err) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    err = dir + ": not a folder";
    return false;
  }
  files.clear();
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (!it->is_regular_file(ec)) continue;
    const std::string e = lower_ext(it->path());
    if (e == ".pgm" || e == ".jpg" || e == ".jpeg") files.push_back(it->path().string());
  }
  if (ec) {
    err = dir + ": cannot list: " + ec.message();
    return false;
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    err = dir + ": no frames (*.pgm, *.jpg) in the folder";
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
  GreyImage img;
  for (const std::string& file : files) {
    const std::string e = lower_ext(file);
    if (e != ".pgm") {
      err = file + ": JPEG frames are not read by this build (PGM only)";
      return false;
    }
    if (!read_pgm(file, img, err)) return false;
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
  GreyImage img;
  if (!read_pgm(file, img, err)) return false;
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
