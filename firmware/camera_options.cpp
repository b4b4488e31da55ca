// SPDX-License-Identifier: MIT
#include "firmware/camera_options.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace lrnav::fw {

void declare_camera_options(Args& a, const char* default_fps) {
  a.option("--device", "PATH", "V4L2 capture device, e.g. /dev/video0");
  a.option("--formats", "LIST", "pixel formats in order of preference (GREY, YUYV, MJPG)", "GREY,YUYV,MJPG");
  a.option("--size", "WxH", "preferred capture size (the nearest offered one is used)", "640x480");
  a.option("--fps", "HZ", "frame rate to ask for (0: the device's)", default_fps);
  a.option("--buffers", "N", "memory-mapped buffers in the ring", "4");
}

bool parse_format_list(const char* text, v4l2::FormatRequest& req, char* bad, int bad_size) {
  req.n_formats = 0;
  if (text == nullptr || *text == '\0') {
    std::snprintf(bad, static_cast<size_t>(bad_size), "(empty)");
    return false;
  }
  const char* p = text;
  while (*p != '\0') {
    const char* comma = std::strchr(p, ',');
    const size_t n = comma ? static_cast<size_t>(comma - p) : std::strlen(p);
    char item[16] = {};
    if (n == 0 || n >= sizeof item || req.n_formats >= v4l2::kMaxPreferences) {
      std::snprintf(bad, static_cast<size_t>(bad_size), "%.*s", static_cast<int>(n < 15 ? n : 15), p);
      if (req.n_formats >= v4l2::kMaxPreferences) std::snprintf(bad, static_cast<size_t>(bad_size), "more than %d formats", v4l2::kMaxPreferences);
      return false;
    }
    std::memcpy(item, p, n);
    uint32_t code = 0;
    if (!v4l2::parse_fourcc(item, code)) {
      std::snprintf(bad, static_cast<size_t>(bad_size), "%s", item);
      return false;
    }
    req.formats[static_cast<size_t>(req.n_formats++)] = code;
    if (!comma) break;
    p = comma + 1;
    if (*p == '\0') {
      std::snprintf(bad, static_cast<size_t>(bad_size), "(empty item)");
      return false;
    }
  }
  return req.n_formats > 0;
}

bool parse_size(const char* text, uint32_t& w, uint32_t& h) {
  if (text == nullptr) return false;
  const char* x = std::strchr(text, 'x');
  if (x == nullptr || x == text) return false;
  char left[16] = {};
  const size_t n = static_cast<size_t>(x - text);
  if (n >= sizeof left) return false;
  std::memcpy(left, text, n);
  long lw = 0, lh = 0;
  if (!parse_long(left, lw) || !parse_long(x + 1, lh)) return false;
  if (lw < 1 || lh < 1 || lw > 16384 || lh > 16384) return false;
  w = static_cast<uint32_t>(lw);
  h = static_cast<uint32_t>(lh);
  return true;
}

bool read_camera_options(const Args& a, const char* command, v4l2::V4l2Config& cfg) {
  const char* dev = a.value("--device");
  if (dev == nullptr) {
    std::fprintf(stderr, "lrnav %s: option '--device' is required (e.g. --device /dev/video0)\n", command);
    return false;
  }
  if (!cfg.set_device(dev)) {
    std::fprintf(stderr, "lrnav %s: option '--device': '%s' is not a usable path\n", command, dev);
    return false;
  }
  char bad[48] = {};
  if (!parse_format_list(a.value("--formats"), cfg.request, bad, sizeof bad)) {
    std::fprintf(stderr, "lrnav %s: option '--formats': '%s' is not one of GREY, YUYV, MJPG, JPEG (at most %d, comma-separated)\n",
                 command, bad, v4l2::kMaxPreferences);
    return false;
  }
  uint32_t w = 0, h = 0;
  if (!parse_size(a.value("--size"), w, h) || w < cfg.request.min_width || h < cfg.request.min_height) {
    std::fprintf(stderr, "lrnav %s: option '--size': '%s' is not WIDTHxHEIGHT of at least %ux%u\n", command,
                 a.value("--size"), cfg.request.min_width, cfg.request.min_height);
    return false;
  }
  cfg.request.width = w;
  cfg.request.height = h;
  double fps = 0;
  if (!a.get_double("--fps", 0.0, 1000.0, fps)) return false;
  cfg.request.fps = fps;
  long nb = 0;
  if (!a.get_int("--buffers", 2, static_cast<long>(v4l2::kMaxBuffers), nb)) return false;
  cfg.buffers = static_cast<uint32_t>(nb);
  return true;
}

}  // namespace lrnav::fw
