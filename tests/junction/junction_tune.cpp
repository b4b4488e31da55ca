// SPDX-License-Identifier: MIT
// Exploration tool (not a test): grid search of frame-entropy variants and classifier
// parameters over the shared junction sweeps. Prints the best settings.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
#include <algorithm>

#include "core/decimate.h"
#include "core/histogram.h"
#include "core/junction_classifier.h"
#include "firmware/junction_sweep.h"

using namespace lrnav;

struct Sweep { std::string name; char type; std::vector<float> open_rel; std::vector<NavFrame> frames; };

static std::vector<float> parse_opens(const std::string& meta) {
  std::vector<float> v;
  auto p = meta.find("\"open_yaw_deg\"");
  auto a = meta.find('[', p), b = meta.find(']', a);
  std::stringstream ss(meta.substr(a + 1, b - a - 1));
  std::string tok;
  while (std::getline(ss, tok, ',')) v.push_back(std::stof(tok));
  return v;
}

template <int B>
float ent(const NavFrame& f, int r0, int r1, int band, bool grad) {
  Histogram<B> h;
  const int x0 = (32 - band) / 2;
  for (int y = r0; y < r1; ++y)
    for (int x = x0; x < x0 + band; ++x) {
      if (!grad) { h.add(f.at(x, y)); continue; }
      if (x + 1 >= 32 || y + 1 >= 24) continue;
      int g = std::abs(f.at(x + 1, y) - f.at(x, y)) + std::abs(f.at(x, y + 1) - f.at(x, y));
      h.add(static_cast<uint8_t>(std::min(255, g * 4)));
    }
  return entropy_bits(h);
}

int main() {
  const std::string R = std::string(LRNAV_SHARED_DIR) + "/datasets/corridor-renders/";
  std::vector<Sweep> sw;
  for (const char* s : {"00D","00L","00M","00T","00X","01D","01L","01M","01T","01X","02D","02L","02M","02T","02X"}) {
    Sweep S; S.name = s; S.type = s[2];
    std::ifstream m(R + "junction_" + s + "/meta.json"); std::stringstream ms; ms << m.rdbuf();
    std::ifstream t(R + "junction_" + s + "/truth.csv"); std::string line; std::getline(t, line); std::getline(t, line);
    const float y0 = std::stof(line.substr(line.find(',') + 1));
    for (float o : parse_opens(ms.str())) S.open_rel.push_back(std::fmod(o - y0 + 720.0f, 360.0f));
    std::vector<std::string> files; std::string err;
    fw::list_frames(R + "junction_" + s, files, err);
    for (auto& f : files) { fw::GreyImage img; fw::read_pgm(f, img, err); NavFrame nf; decimate(img.view(), DecimateMode::pick, nf); S.frames.push_back(nf); }
    sw.push_back(std::move(S));
  }
  struct Best { int correct = -1; float maxerr = 1e9; std::string desc; };
  Best best;
  for (int grad = 0; grad < 2; ++grad)
  for (int rr : {24, 16, 12, 8})
  for (int band : {32, 24, 16, 8})
  for (int bins : {16, 32, 64, 256}) {
    std::vector<std::vector<float>> curves;
    for (auto& S : sw) {
      std::vector<float> c;
      for (auto& f : S.frames) {
        float e = bins == 16 ? ent<16>(f, 0, rr, band, grad) : bins == 32 ? ent<32>(f, 0, rr, band, grad) : bins == 64 ? ent<64>(f, 0, rr, band, grad) : ent<256>(f, 0, rr, band, grad);
        c.push_back(e);
      }
      curves.push_back(c);
    }
    int good = 0;
    for (float sig : {6.f, 9.f, 12.f})
    for (float sep : {60.f})
    for (float prom : {0.3f, 0.35f, 0.4f, 0.45f, 0.5f, 0.55f, 0.6f}) {
      JunctionParams p; p.smooth_sigma_deg = sig; p.deriv_sigma_deg = 3; p.min_separation_deg = sep; p.min_prominence = prom;
      int correct = 0; float maxerr = 0;
      for (size_t i = 0; i < sw.size(); ++i) {
        JunctionResult r;
        classify_junction(curves[i].data(), 120, 3.0f, p, r);
        if (junction_letter(r.type)[0] == sw[i].type && r.n_open == (int)sw[i].open_rel.size()) {
          ++correct;
          for (float o : sw[i].open_rel) {
            float bestd = 360;
            for (int k = 0; k < r.n_open; ++k) { float d = std::fabs(std::fmod(r.open_deg[k] - o + 540.0f, 360.0f) - 180.0f); bestd = std::min(bestd, d); }
            maxerr = std::max(maxerr, bestd);
          }
        }
      }
      if (correct == 15 && maxerr <= 15) ++good;
      if (grad == 1 && rr == 16 && band == 8 && bins == 16) std::printf("  sig %.0f sep %.0f prom %.2f: %d maxerr %.1f\n", sig, sep, prom, correct, maxerr);
    }
    if (good > 0) std::printf("good %2d/80  grad %d rows %d band %d bins %d\n", good, grad, rr, band, bins);
  }
}
