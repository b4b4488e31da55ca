// SPDX-License-Identifier: MIT
#include "firmware/report/frames.h"

#include <dirent.h>
#include <turbojpeg.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstring>

#include "core/decimate.h"
#include "firmware/report/logs.h"
#include "firmware/report/notes.h"

namespace lrnav::report {
namespace {

bool ends_with(const std::string& s, const char* suf) {
  const size_t n = std::strlen(suf);
  if (s.size() < n) return false;
  for (size_t i = 0; i < n; ++i)
    if (std::tolower(static_cast<unsigned char>(s[s.size() - n + i])) != suf[i]) return false;
  return true;
}

// Reads the next PGM header integer, skipping blanks and # comments.
bool pgm_int(const std::string& d, size_t& p, long& v) {
  for (;;) {
    while (p < d.size() && std::isspace(static_cast<unsigned char>(d[p]))) ++p;
    if (p < d.size() && d[p] == '#') {
      while (p < d.size() && d[p] != '\n') ++p;
      continue;
    }
    break;
  }
  if (p >= d.size() || !std::isdigit(static_cast<unsigned char>(d[p]))) return false;
  v = 0;
  while (p < d.size() && std::isdigit(static_cast<unsigned char>(d[p]))) {
    v = v * 10 + (d[p] - '0');
    if (v > 1000000) return false;
    ++p;
  }
  return true;
}

bool decode_pgm(const std::string& d, std::vector<uint8_t>& px, int& w, int& h, std::string& error) {
  size_t p = 2;
  long lw, lh, maxval;
  if (!pgm_int(d, p, lw) || !pgm_int(d, p, lh) || !pgm_int(d, p, maxval)) {
    error = "PGM header is malformed";
    return false;
  }
  if (lw < 1 || lh < 1 || lw > 20000 || lh > 20000 || maxval < 1 || maxval > 255) {
    error = "PGM size " + std::to_string(lw) + "x" + std::to_string(lh) + " or maxval " + std::to_string(maxval) +
            " not supported";
    return false;
  }
  ++p;  // the single blank after maxval
  const size_t need = static_cast<size_t>(lw) * static_cast<size_t>(lh);
  if (d.size() < p || d.size() - p < need) {
    error = "PGM truncated: " + std::to_string(d.size() > p ? d.size() - p : 0) + " of " + std::to_string(need) +
            " pixel bytes";
    return false;
  }
  w = static_cast<int>(lw);
  h = static_cast<int>(lh);
  px.assign(d.begin() + static_cast<std::ptrdiff_t>(p), d.begin() + static_cast<std::ptrdiff_t>(p + need));
  if (maxval != 255)
    for (uint8_t& v : px) v = static_cast<uint8_t>(std::min(255L, v * 255L / maxval));
  return true;
}

bool decode_jpeg(const std::string& d, std::vector<uint8_t>& px, int& w, int& h, std::string& error) {
  tjhandle tj = tjInitDecompress();
  if (!tj) {
    error = "TurboJPEG could not start";
    return false;
  }
  int sub = 0, cs = 0;
  auto* src = reinterpret_cast<const unsigned char*>(d.data());
  const auto n = static_cast<unsigned long>(d.size());
  bool ok = tjDecompressHeader3(tj, src, n, &w, &h, &sub, &cs) == 0 && w > 0 && h > 0 && w <= 20000 && h <= 20000;
  if (ok) {
    px.assign(static_cast<size_t>(w) * static_cast<size_t>(h), 0);
    ok = tjDecompress2(tj, src, n, px.data(), w, 0, h, TJPF_GRAY, TJFLAG_ACCURATEDCT) == 0;
  }
  if (!ok) error = std::string("JPEG: ") + tjGetErrorStr2(tj);
  tjDestroy(tj);
  return ok;
}

}  // namespace

bool load_frame32(const std::string& path, Frame32& out, std::string& error) {
  Notes notes;
  std::string d;
  if (!read_file(path, d, notes)) {
    error = notes.all().empty() ? "cannot read" : notes.all().front().what;
    return false;
  }
  std::vector<uint8_t> px;
  int w = 0, h = 0;
  if (d.size() >= 2 && d[0] == 'P' && d[1] == '5') {
    if (!decode_pgm(d, px, w, h, error)) return false;
  } else if (d.size() >= 3 && static_cast<uint8_t>(d[0]) == 0xFF && static_cast<uint8_t>(d[1]) == 0xD8) {
    if (!decode_jpeg(d, px, w, h, error)) return false;
  } else {
    error = "neither a PGM (P5) nor a JPEG file";
    return false;
  }
  GreyView v{px.data(), w, h, w, 1};
  if (!decimate(v, DecimateMode::pick, out).ok()) {
    error = "image " + std::to_string(w) + "x" + std::to_string(h) + " is smaller than 32x24";
    return false;
  }
  return true;
}

std::vector<std::string> list_frames(const std::string& dir) {
  std::vector<std::string> names;
  DIR* d = ::opendir(dir.c_str());
  if (!d) return names;
  while (const dirent* e = ::readdir(d)) {
    const std::string n = e->d_name;
    if (ends_with(n, ".pgm") || ends_with(n, ".jpg") || ends_with(n, ".jpeg")) names.push_back(n);
  }
  ::closedir(d);
  std::sort(names.begin(), names.end());
  for (std::string& n : names) n = dir + "/" + n;
  return names;
}

}  // namespace lrnav::report
