// SPDX-License-Identifier: MIT
// Peak finding and classification on synthetic entropy curves and synthetic sweeps.
#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <random>
#include <vector>

#include "core/junction_classifier.h"
#include "core/opening_entropy.h"

namespace lrnav {
namespace {

float circ(float a, float b) {
  float d = std::fabs(std::fmod(a - b + 720.0f, 360.0f));
  return d > 180.0f ? 360.0f - d : d;
}

// Baseline 3 bits plus one Gaussian bump of height h and width sigma per opening.
std::vector<float> curve(float step, std::initializer_list<float> opens, float sigma = 18.0f, float h = 1.5f,
                         float noise = 0.0f, unsigned seed = 1) {
  const int n = static_cast<int>(std::lround(360.0f / step));
  std::vector<float> e(static_cast<size_t>(n), 3.0f);
  std::mt19937 rng(seed);
  std::normal_distribution<float> nd(0.0f, 1.0f);
  for (int k = 0; k < n; ++k) {
    const float th = static_cast<float>(k) * step;
    for (float o : opens) {
      const float d = circ(th, o);
      e[static_cast<size_t>(k)] += h * std::exp(-d * d / (2.0f * sigma * sigma));
    }
    e[static_cast<size_t>(k)] += noise * nd(rng);
  }
  return e;
}

JunctionResult run(const std::vector<float>& e, float step, const JunctionParams& p = {}) {
  JunctionResult r;
  EXPECT_TRUE(classify_junction(e.data(), static_cast<int>(e.size()), step, p, r).ok()) << junction_fault_text(r.fault);
  return r;
}

void expect_open(const JunctionResult& r, std::initializer_list<float> opens, float tol) {
  ASSERT_EQ(r.n_open, static_cast<int>(opens.size()));
  for (float o : opens) {
    float best = 360.0f;
    for (int i = 0; i < r.n_open; ++i) best = std::min(best, circ(r.open_deg[static_cast<size_t>(i)], o));
    EXPECT_LE(best, tol) << "open direction " << o;
  }
  for (int i = 0; i < r.n_open; ++i) {
    EXPECT_GE(r.open_deg[static_cast<size_t>(i)], 0.0f);
    EXPECT_LT(r.open_deg[static_cast<size_t>(i)], 360.0f);
    if (i > 0) {
      EXPECT_GT(r.open_deg[static_cast<size_t>(i)], r.open_deg[static_cast<size_t>(i - 1)]);
    }
  }
}

TEST(JunctionClassifier, Letters) {
  EXPECT_STREQ(junction_letter(JunctionType::dead_end), "D");
  EXPECT_STREQ(junction_letter(JunctionType::middle), "M");
  EXPECT_STREQ(junction_letter(JunctionType::l_junction), "L");
  EXPECT_STREQ(junction_letter(JunctionType::t_junction), "T");
  EXPECT_STREQ(junction_letter(JunctionType::cross), "X");
}

TEST(JunctionClassifier, EachTypeFromCleanCurves) {
  struct Case { std::initializer_list<float> opens; JunctionType t; };
  const Case cases[] = {{{150.0f}, JunctionType::dead_end},
                        {{20.0f, 200.0f}, JunctionType::middle},
                        {{60.0f, 150.0f}, JunctionType::l_junction},
                        {{60.0f, 150.0f, 240.0f}, JunctionType::t_junction},
                        {{30.0f, 120.0f, 210.0f, 300.0f}, JunctionType::cross}};
  for (const Case& c : cases) {
    const JunctionResult r = run(curve(3.0f, c.opens), 3.0f);
    EXPECT_TRUE(r.valid);
    EXPECT_EQ(r.type, c.t) << junction_letter(r.type);
    expect_open(r, c.opens, 1.5f);
    EXPECT_GT(r.confidence, 0.8f);
  }
}

TEST(JunctionClassifier, PeaksThatWrapAroundZero) {
  // A peak centred on 359 degrees spans both ends of the sample vector.
  JunctionResult r = run(curve(3.0f, {359.0f, 179.0f}), 3.0f);
  EXPECT_EQ(r.type, JunctionType::middle);
  expect_open(r, {359.0f, 179.0f}, 1.5f);
  // Exactly on sample 0, and just after it.
  r = run(curve(3.0f, {0.0f}), 3.0f);
  EXPECT_EQ(r.type, JunctionType::dead_end);
  expect_open(r, {0.0f}, 1.5f);
  r = run(curve(2.0f, {1.0f, 91.0f, 181.0f, 271.0f}), 2.0f);
  EXPECT_EQ(r.type, JunctionType::cross);
  expect_open(r, {1.0f, 91.0f, 181.0f, 271.0f}, 1.5f);
}

TEST(JunctionClassifier, StepSizeDoesNotChangeTheAnswer) {
  for (float step : {1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 7.5f}) {
    const JunctionResult r = run(curve(step, {45.0f, 135.0f, 315.0f}, 18.0f, 1.5f, 0.05f), step);
    EXPECT_EQ(r.type, JunctionType::t_junction) << "step " << step;
    expect_open(r, {45.0f, 135.0f, 315.0f}, 3.0f);
  }
}

TEST(JunctionClassifier, NoisyCurvesKeepTheirType) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const JunctionResult r = run(curve(3.0f, {60.0f, 150.0f}, 18.0f, 1.5f, 0.12f, seed), 3.0f);
    EXPECT_EQ(r.type, JunctionType::l_junction) << "seed " << seed;
    expect_open(r, {60.0f, 150.0f}, 6.0f);
  }
}

TEST(JunctionClassifier, MinimumSeparationMergesClosePeaks) {
  // Two equal narrow bumps 30 degrees apart, with a clear dip between them.
  const std::vector<float> e = curve(1.0f, {100.0f, 130.0f}, 6.0f);
  JunctionParams p;
  p.smooth_sigma_deg = 2.0f;
  p.deriv_sigma_deg = 2.0f;
  p.min_prominence = 0.05f;
  p.min_separation_deg = 60.0f;
  JunctionResult r = run(e, 1.0f, p);
  EXPECT_EQ(r.n_open, 1);
  EXPECT_EQ(r.type, JunctionType::dead_end);
  p.min_separation_deg = 20.0f;
  r = run(e, 1.0f, p);
  EXPECT_EQ(r.n_open, 2);
  EXPECT_EQ(r.type, JunctionType::l_junction);
  expect_open(r, {100.0f, 130.0f}, 1.5f);
}

TEST(JunctionClassifier, WeakBumpsAreRejected) {
  // Two strong openings and a bump of a tenth of their height: an M, the bump a rejected candidate.
  std::vector<float> e = curve(3.0f, {0.0f, 180.0f});
  const std::vector<float> bump = curve(3.0f, {90.0f}, 10.0f, 0.15f);
  for (size_t i = 0; i < e.size(); ++i) e[i] += bump[i] - 3.0f;
  const JunctionResult r = run(e, 3.0f);
  EXPECT_EQ(r.type, JunctionType::middle);
  bool seen = false;
  for (int i = 0; i < r.n_peaks; ++i) {
    const JunctionPeak& pk = r.peaks[static_cast<size_t>(i)];
    if (!pk.accepted && circ(pk.deg, 90.0f) < 5.0f) seen = true;
  }
  EXPECT_TRUE(seen);
  EXPECT_LT(r.confidence, 1.0f);
}

TEST(JunctionClassifier, GaussianFitBetweenValleys) {
  const JunctionResult r = run(curve(1.0f, {200.0f}, 20.0f), 1.0f);
  ASSERT_EQ(r.n_open, 1);
  const JunctionPeak* pk = nullptr;
  for (int i = 0; i < r.n_peaks; ++i) {
    if (r.peaks[static_cast<size_t>(i)].accepted) pk = &r.peaks[static_cast<size_t>(i)];
  }
  ASSERT_NE(pk, nullptr);
  EXPECT_NEAR(pk->mu_deg, 200.0f, 1.0f);
  // sqrt(20^2 + 9^2) = 21.9 after smoothing; the fit sees the bump above its valleys only.
  EXPECT_GT(pk->sigma_deg, 15.0f);
  EXPECT_LT(pk->sigma_deg, 30.0f);
  EXPECT_NEAR(pk->amplitude, 1.5f * 20.0f / 21.93f, 0.1f);
  EXPECT_EQ(pk->left_valley_deg, pk->right_valley_deg);  // a single peak: one valley
  EXPECT_GT(circ(pk->left_valley_deg, 200.0f), 90.0f);
}

TEST(JunctionClassifier, FiveOpeningsKeepTheFourStrongest) {
  std::vector<float> e = curve(2.0f, {0.0f, 72.0f, 144.0f, 216.0f, 288.0f});
  const std::vector<float> weak = curve(2.0f, {0.0f}, 18.0f, -0.6f);
  for (size_t i = 0; i < e.size(); ++i) e[i] += weak[i] - 3.0f;
  JunctionParams p;
  p.min_prominence = 0.1f;
  const JunctionResult r = run(e, 2.0f, p);
  EXPECT_EQ(r.type, JunctionType::cross);
  expect_open(r, {72.0f, 144.0f, 216.0f, 288.0f}, 2.0f);
}

TEST(JunctionClassifier, BadInputIsNamedNotGuessed) {
  JunctionResult r;
  const std::vector<float> e = curve(3.0f, {90.0f});
  EXPECT_EQ(classify_junction(e.data(), 100, 3.0f, {}, r).code, Errc::invalid_argument);
  EXPECT_EQ(r.fault, JunctionFault::not_full_turn);
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(classify_junction(e.data(), 120, 2.0f, {}, r).code, Errc::invalid_argument);
  EXPECT_EQ(r.fault, JunctionFault::not_full_turn);
  EXPECT_EQ(classify_junction(e.data(), 8, 45.0f, {}, r).code, Errc::invalid_argument);
  EXPECT_EQ(r.fault, JunctionFault::too_few_frames);
  EXPECT_EQ(classify_junction(nullptr, 120, 3.0f, {}, r).code, Errc::invalid_argument);
  EXPECT_EQ(classify_junction(e.data(), 120, 0.0f, {}, r).code, Errc::invalid_argument);
  EXPECT_EQ(r.fault, JunctionFault::bad_step);
  EXPECT_EQ(classify_junction(e.data(), 120, NAN, {}, r).code, Errc::invalid_argument);
  EXPECT_EQ(r.fault, JunctionFault::bad_step);
  std::vector<float> big(2000, 1.0f);
  EXPECT_EQ(classify_junction(big.data(), 2000, 0.18f, {}, r).code, Errc::invalid_argument);
  EXPECT_EQ(r.fault, JunctionFault::too_many_samples);
  std::vector<float> bad = e;
  bad[17] = NAN;
  EXPECT_EQ(classify_junction(bad.data(), 120, 3.0f, {}, r).code, Errc::invalid_argument);
  EXPECT_EQ(r.fault, JunctionFault::non_finite);
  const std::vector<float> flat(120, 4.0f);
  EXPECT_EQ(classify_junction(flat.data(), 120, 3.0f, {}, r).code, Errc::not_supported);
  EXPECT_EQ(r.fault, JunctionFault::flat_signal);
  JunctionParams p;
  p.min_separation_deg = -1.0f;
  EXPECT_EQ(classify_junction(e.data(), 120, 3.0f, p, r).code, Errc::invalid_argument);
  EXPECT_EQ(r.fault, JunctionFault::bad_params);
  for (JunctionFault f : {JunctionFault::bad_params, JunctionFault::not_full_turn, JunctionFault::flat_signal}) {
    EXPECT_GT(std::string(junction_fault_text(f)).size(), 10u);
  }
}

// A synthetic sweep: frame k looks at heading k*step; a share of the pixels (falling off with
// the angle to the nearest opening) carries random grey levels, the rest is plain grey.
std::vector<float> synthetic_sweep(float step, std::initializer_list<float> opens, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> tex(60, 200);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const int n = static_cast<int>(std::lround(360.0f / step));
  std::vector<float> e;
  for (int k = 0; k < n; ++k) {
    const float th = static_cast<float>(k) * step;
    float p = 0.02f;  // share of textured pixels
    for (float o : opens) {
      const float d = circ(th, o);
      p = std::max(p, 0.6f * std::exp(-d * d / (2.0f * 14.0f * 14.0f)));
    }
    Frame32 f;
    for (int y = 0; y < 24; ++y) {
      for (int x = 0; x < 32; ++x) f.at(x, y) = static_cast<uint8_t>(u(rng) < p ? tex(rng) : 120);
    }
    e.push_back(opening_entropy(f));
  }
  return e;
}

TEST(JunctionClassifier, EachTypeFromSyntheticSweeps) {
  struct Case { std::initializer_list<float> opens; JunctionType t; };
  const Case cases[] = {{{180.0f}, JunctionType::dead_end},
                        {{0.0f, 180.0f}, JunctionType::middle},
                        {{90.0f, 180.0f}, JunctionType::l_junction},
                        {{90.0f, 180.0f, 270.0f}, JunctionType::t_junction},
                        {{0.0f, 90.0f, 180.0f, 270.0f}, JunctionType::cross}};
  unsigned seed = 7;
  for (const Case& c : cases) {
    const std::vector<float> e = synthetic_sweep(3.0f, c.opens, seed++);
    const JunctionResult r = run(e, 3.0f);
    EXPECT_EQ(r.type, c.t) << "got " << junction_letter(r.type);
    expect_open(r, c.opens, 6.0f);
  }
}

TEST(OpeningEntropy, FlatFrameIsZeroTexturedIsHigh) {
  Frame32 f;
  f.px.fill(100);
  EXPECT_EQ(opening_entropy(f), 0.0f);
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> tex(100, 140);
  for (uint8_t& v : f.px) v = static_cast<uint8_t>(tex(rng));
  EXPECT_GT(opening_entropy(f), 2.0f);
  // Only the band counts: texture outside columns 12..19 and rows 0..15 changes nothing.
  f.px.fill(100);
  for (int y = 0; y < 24; ++y) {
    for (int x = 0; x < 32; ++x) {
      if (x < 11 || x > 20 || y > 16) f.at(x, y) = static_cast<uint8_t>(tex(rng));
    }
  }
  EXPECT_EQ(opening_entropy(f), 0.0f);
}

}  // namespace
}  // namespace lrnav
