// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "core/decimate.h"

#include "core/measure_phase.h"
#include "heading_test_frames.h"

namespace lrnav {
namespace {

// Double-precision reference of the aggregate phase (same edge selection rules): the edge
// pixels with their weight |g| c and edge direction, then the score of a column.
struct RefEdge {
  double x, y, w, ex, ey;
};

template <int W, int H>
std::vector<RefEdge> reference_edges(const Frame<W, H>& f, double yh) {
  std::array<double, W * H> gx{}, gy{};
  double maxm = 0;
  for (int y = 1; y < H - 1; ++y)
    for (int x = 1; x < W - 1; ++x) {
      auto p = [&](int xx, int yy) { return static_cast<double>(f.at(xx, yy)); };
      gx[y * W + x] = p(x + 1, y - 1) + 2 * p(x + 1, y) + p(x + 1, y + 1) - p(x - 1, y - 1) - 2 * p(x - 1, y) - p(x - 1, y + 1);
      gy[y * W + x] = p(x - 1, y + 1) + 2 * p(x, y + 1) + p(x + 1, y + 1) - p(x - 1, y - 1) - 2 * p(x, y - 1) - p(x + 1, y - 1);
      maxm = std::max(maxm, std::hypot(gx[y * W + x], gy[y * W + x]));
    }
  const double thr = std::max(30.0, 0.15 * maxm);
  std::vector<RefEdge> edges;
  for (int y = 1; y < H - 1; ++y) {
    if (std::fabs(yh - y) < 1.5) continue;
    for (int x = 1; x < W - 1; ++x) {
      const double m = std::hypot(gx[y * W + x], gy[y * W + x]);
      if (m < thr) continue;
      double jxx = 0, jxy = 0, jyy = 0;
      for (int yy = std::max(1, y - 1); yy <= std::min(H - 2, y + 1); ++yy)
        for (int xx = std::max(1, x - 1); xx <= std::min(W - 2, x + 1); ++xx) {
          jxx += gx[yy * W + xx] * gx[yy * W + xx];
          jxy += gx[yy * W + xx] * gy[yy * W + xx];
          jyy += gy[yy * W + xx] * gy[yy * W + xx];
        }
      const double r = std::hypot(jxx - jyy, 2 * jxy);
      if (r <= 0) continue;
      const double t = 0.5 * std::atan2(2 * jxy, jxx - jyy);  // gradient orientation
      const double ex = -std::sin(t), ey = std::cos(t);
      if (std::fabs(ex) < std::sin(15 * M_PI / 180) || std::fabs(ey) < std::sin(10 * M_PI / 180)) continue;
      edges.push_back({static_cast<double>(x), static_cast<double>(y), m * (r / (jxx + jyy)), ex, ey});
    }
  }
  return edges;
}

double reference_score(const std::vector<RefEdge>& edges, double yh, double xv) {
  double s = 0;
  for (const RefEdge& e : edges) {
    const double vx = xv - e.x, vy = yh - e.y;
    const double sa = (e.ex * vy - e.ey * vx) / std::hypot(vx, vy);
    const double k = 1 - (sa * sa) / std::pow(std::sin(12 * M_PI / 180), 2);
    if (k > 0) s += e.w * k;
  }
  return s;
}

template <int W, int H>
double reference_score(const Frame<W, H>& f, double yh, double xv) {
  return reference_score(reference_edges<W, H>(f, yh), yh, xv);
}

TEST(MeasurePhase, ScoreMatchesDoubleReferenceOnRandomAndFanFrames) {
  std::mt19937 rng(21);
  for (int t = 0; t < 12; ++t) {
    const Frame32 f = t % 2 ? test::random_frame<32, 24>(rng)
                            : test::fan_frame<32, 24>(4.0 + 2.0 * t, 11.5, &rng, 3.0);
    PhaseEdges<32, 24> e;
    phase_edges<32, 24>(f, 11.5f, e);
    for (float xv : {2.0f, 9.25f, 15.5f, 22.0f, 29.75f}) {
      const double ref = reference_score<32, 24>(f, 11.5, xv);
      const double got = phase_score<32, 24>(e, 11.5f, xv);
      EXPECT_NEAR(got, ref, 1e-3 * ref + 0.05) << t << " " << xv;
    }
  }
}

// The accumulated profile (each edge votes only into its support [lo, hi]) equals the score
// of every candidate column against every edge, and no edge has a positive vote outside its
// support; on all four frame sizes.
template <int W, int H>
void check_profile(std::mt19937& rng) {
  const float yh = 0.5f * static_cast<float>(H - 1);
  for (int t = 0; t < 8; ++t) {
    const Frame<W, H> f = t % 2 ? test::random_frame<W, H>(rng)
                                : test::fan_frame<W, H>(0.15 * W * (1 + t), yh, &rng, 3.0);
    PhaseEdges<W, H> e;
    phase_edges<W, H>(f, yh, e);
    std::array<float, W> prof{};
    phase_profile<W, H>(e, prof);
    for (int c = 0; c < W; ++c) {
      const float s = phase_score<W, H>(e, yh, static_cast<float>(c));
      EXPECT_NEAR(prof[c], s, 1e-4f * s + 1e-3f) << W << " " << t << " " << c;
    }
    PhaseEdges<W, H> one;
    for (int k = 0; k < e.n; ++k) {
      one.n = 1;
      one.x[0] = e.x[k]; one.lever2[0] = e.lever2[k]; one.uc[0] = e.uc[k];
      one.f[0] = e.f[k]; one.w[0] = 1.0f; one.lo[0] = e.lo[k]; one.hi[0] = e.hi[k];
      for (float xv = -0.5f; xv <= W - 0.5f; xv += 0.0625f)
        if (xv < e.lo[k] - 1e-3f || xv > e.hi[k] + 1e-3f) {
          ASSERT_LE((phase_score<W, H>(one, yh, xv)), 1e-4f) << W << " edge " << k << " at " << xv;
        }
    }
  }
}

TEST(MeasurePhase, ProfileEqualsTheScoreOfEveryColumnOnEveryFrameSize) {
  std::mt19937 rng(8);
  check_profile<64, 48>(rng);
  check_profile<32, 24>(rng);
  check_profile<16, 12>(rng);
  check_profile<8, 6>(rng);
}

TEST(MeasurePhase, FanOfEdgesGivesItsCentreColumn) {
  std::mt19937 rng(4);
  for (double xv : {5.0, 9.3, 15.5, 18.75, 26.0}) {
    const Frame32 f = test::fan_frame<32, 24>(xv, 11.5, &rng, 2.5);
    const ColumnEstimate e = measure_phase(f, frame_stats(f), 11.5f);
    ASSERT_TRUE(e.valid) << xv;
    EXPECT_NEAR(e.col, xv, 0.3) << xv;
  }
  // 64x48: centre at 64-px column 2 * 20.25 + 0.5 = 41 -> 32-px column 20.25.
  const Frame<64, 48> big = test::fan_frame<64, 48>(41.0, 23.5, &rng, 2.5);
  const ColumnEstimate e = measure_phase(big, frame_stats(big), 23.5f);
  ASSERT_TRUE(e.valid);
  EXPECT_NEAR(e.col, 20.25, 0.3);
}

// The whole measure from its definition (core/measure_phase.h), in double: AP at every whole
// column from reference_score, argmax, the 1/8-pixel grid within +-1/2 pixel and a parabola;
// confidence AP(peak) / sum |g| c. `tie` is set when the coarse argmax is not clear (the two
// best columns within 1e-4 relative), where float and double may pick differently.
template <int W, int H>
ColumnEstimate reference_measure(const Frame<W, H>& f, double yh, bool& tie) {
  ColumnEstimate est;
  tie = false;
  if (!informative(frame_stats(f))) return est;
  const std::vector<RefEdge> edges = reference_edges<W, H>(f, yh);
  double total = 0;
  for (const RefEdge& e : edges) total += e.w;
  if (edges.size() < 3 || !(total > 0)) return est;
  std::array<double, W> prof{};
  for (int c = 0; c < W; ++c) prof[c] = reference_score(edges, yh, c);
  auto close = [](double a, double b) { return std::fabs(a - b) <= 1e-4 * std::max(std::fabs(a), 1e-9); };
  int best = 0;
  for (int c = 1; c < W; ++c)
    if (prof[c] > prof[best]) best = c;
  for (int c = 0; c < W; ++c)
    if (c != best && close(prof[c], prof[best])) tie = true;
  std::array<double, 9> fs{};
  for (int j = 0; j < 9; ++j) fs[j] = reference_score(edges, yh, best + 0.125 * (j - 4));
  int fb = 0;
  for (int j = 1; j < 9; ++j)
    if (fs[j] > fs[fb]) fb = j;
  double off = 0;
  if (fb > 0 && fb < 8) {
    const double l = fs[fb - 1], m = fs[fb], r = fs[fb + 1], d = l - 2 * m + r;
    if (d != 0) off = std::clamp(0.5 * (l - r) / d, -0.5, 0.5);
  }
  double col = best + 0.125 * (fb - 4 + off);
  col = std::clamp(col, -0.5, W - 0.5);
  est.col = to_col32<W>(static_cast<float>(col));
  est.confidence = static_cast<float>(std::min(1.0, fs[fb] / total));
  est.valid = est.confidence > 0.1f;
  return est;
}

// A 160x120 8-bit P5 file, area-decimated (as lrnav replay does); false when absent.
bool load_render(const std::string& path, Frame32& out) {
  std::ifstream in(path, std::ios::binary);
  std::string magic;
  int w = 0, h = 0, maxv = 0;
  if (!(in >> magic >> w >> h >> maxv) || magic != "P5" || maxv != 255) return false;
  in.get();
  std::vector<uint8_t> px(static_cast<size_t>(w * h));
  if (!in.read(reinterpret_cast<char*>(px.data()), static_cast<std::streamsize>(px.size()))) return false;
  return decimate(GreyView{px.data(), w, h, w, 1}, DecimateMode::area, out).ok();
}

template <int W, int H>
void expect_measure_matches_reference(const Frame<W, H>& f, float yh, const std::string& what, int& ties) {
  bool tie = false;
  const ColumnEstimate ref = reference_measure<W, H>(f, yh, tie);
  const ColumnEstimate got = measure_phase<W, H>(f, frame_stats(f), yh);
  if (tie) {
    ++ties;
    return;
  }
  if (std::fabs(ref.confidence - 0.1f) > 1e-3f) {
    EXPECT_EQ(got.valid, ref.valid) << what;
  }
  if (!ref.valid || !got.valid) return;
  EXPECT_NEAR(got.col, ref.col, 0.02) << what;
  EXPECT_NEAR(got.confidence, ref.confidence, 0.005) << what;
}

// The fast path (int16 Sobel, the tensor and tests without roots, the support-limited
// profile in float lanes) against the definition in double, on random, fan and rendered
// frames: the same column within 0.02 px and the same confidence within 0.005 wherever the
// reference's argmax is clear (an edge pixel whose magnitude or orientation sits on a
// threshold may be kept by one and not the other).
TEST(MeasurePhase, FastPathEqualsTheDoubleReferenceOnRandomFanAndRenderedFrames) {
  std::mt19937 rng(33);
  int ties = 0, n = 0;
  for (int t = 0; t < 40; ++t, ++n) {
    const Frame32 f = t % 2 ? test::random_frame<32, 24>(rng)
                            : test::fan_frame<32, 24>(3.0 + 0.65 * t, 11.5, &rng, 3.0);
    expect_measure_matches_reference<32, 24>(f, 11.5f, "synthetic " + std::to_string(t), ties);
  }
  for (int t = 0; t < 8; ++t, ++n) {
    const Frame<64, 48> f = test::fan_frame<64, 48>(8.0 + 6.0 * t, 23.5, &rng, 3.0);
    expect_measure_matches_reference<64, 48>(f, 23.5f, "64x48 fan " + std::to_string(t), ties);
  }
  const std::string root = std::string(LRNAV_SHARED_DIR) + "/datasets/corridor-renders/";
  int renders = 0;
  for (const char* set : {"drive_00c", "drive_02l", "orient_01", "hard_glass", "junction_01T"}) {
    for (int i = 0; i < 200; i += 7) {
      char name[32];
      std::snprintf(name, sizeof name, "/frame_%04d.pgm", i);
      Frame32 f;
      if (!load_render(root + set + name, f)) continue;
      ++renders;
      ++n;
      expect_measure_matches_reference<32, 24>(f, 11.5f, std::string(set) + name, ties);
    }
  }
  if (renders == 0) std::printf("note: no render frames under %s; synthetic frames only\n", root.c_str());
  EXPECT_LE(ties * 10, n) << ties << " of " << n << " frames have no clear argmax";
}

TEST(MeasurePhase, InvalidOnBlankFramesAndOnVerticalStripes) {
  for (int v : {0, 128, 255}) {
    const Frame32 f = test::uniform_frame<32, 24>(static_cast<uint8_t>(v));
    EXPECT_FALSE(measure_phase(f, frame_stats(f), 11.5f).valid);
  }
  // Only vertical edges (door frames): no heading information.
  Frame32 s;
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 32; ++x) s.at(x, y) = (x / 4) % 2 ? 200 : 50;
  EXPECT_FALSE(measure_phase(s, frame_stats(s), 11.5f).valid);
}

}  // namespace
}  // namespace lrnav
