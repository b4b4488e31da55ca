// SPDX-License-Identifier: MIT
#include "report_test_util.h"

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

namespace lrnav::report::test {

TempDir::TempDir(const char* tag) {
  std::string tmpl = std::string("/tmp/lrnav-report-") + tag + "-XXXXXX";
  std::vector<char> buf(tmpl.begin(), tmpl.end());
  buf.push_back('\0');
  const char* d = ::mkdtemp(buf.data());
  path_ = d ? d : "/tmp";
}

TempDir::~TempDir() {
  if (path_.size() > 5 && path_.rfind("/tmp/lrnav-report-", 0) == 0) {
    const std::string cmd = "rm -rf '" + path_ + "'";
    if (std::system(cmd.c_str()) != 0) std::fprintf(stderr, "could not remove %s\n", path_.c_str());
  }
}

RunResult run(const std::string& cmd) { return lrnav::test::run_command("(" + cmd + ") 2>&1"); }

RunResult lrnav(const std::string& args) { return run(std::string(LRNAV_LRNAV_CMD) + " " + args); }

std::string read_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
}

size_t count(const std::string& hay, const std::string& needle) {
  size_t n = 0;
  for (size_t p = hay.find(needle); p != std::string::npos; p = hay.find(needle, p + needle.size())) ++n;
  return n;
}

void write_corridor_frames(const std::string& dir, int n) {
  constexpr int W = 160, H = 120;
  for (int k = 0; k < n; ++k) {
    const double vx = 79.5 - 40.0 * std::sin(k / 7.0) * 0.5, vy = 52.0;
    std::vector<unsigned char> px(static_cast<size_t>(W * H));
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const double dx = x - vx, dy = y - vy;
        int v;
        if (dy > 0 && std::fabs(dx) < dy * 1.6) v = 120 + static_cast<int>(dy * 0.5);          // floor
        else if (dy < 0 && std::fabs(dx) < -dy * 0.8) v = 230;                                // ceiling lights
        else if (dy < 0 && std::fabs(dx) < -dy * 1.6) v = 190;                                // ceiling
        else v = 90 + static_cast<int>(std::fabs(dx) * 0.3);                                  // walls
        if (std::fabs(dx) < 6 && std::fabs(dy) < 6) v = 60;                                   // end wall
        px[static_cast<size_t>(y * W + x)] = static_cast<unsigned char>(std::min(255, std::max(0, v + (x * 7 + y * 13 + k) % 5)));
      }
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%04d.pgm", k);
    std::ofstream f(dir + name, std::ios::binary);
    f << "P5\n" << W << " " << H << "\n255\n";
    f.write(reinterpret_cast<const char*>(px.data()), static_cast<std::streamsize>(px.size()));
  }
}

}  // namespace lrnav::report::test
