// SPDX-License-Identifier: MIT
// Corridor junction classification from the entropy of a 360-degree in-place rotation
// (dissertation section 6.1, results in section 8.5, Table 8.3 and Figure 8.9).
//
// The entropy samples e_k, k = 0..n-1, are taken s = step_deg apart while the robot turns
// clockwise (seen from above), so sample k looks at heading theta_k = k*s from the first one.
// The curve is circular (e_n = e_0). The classifier
//  1. smooths it with a circular Gaussian g_sigma (sigma in degrees, sigma/s samples):
//        E(theta) = sum_j e_j g(theta - theta_j)
//  2. differentiates it with a derivative of Gaussian: D = E * g'_sigma_d;
//  3. takes the zero crossings of D: + to - is a peak (an open corridor), - to + a valley,
//     located to a fraction of a sample by linear interpolation of D;
//  4. keeps peaks whose topographic prominence (height above the higher of the two lowest
//     points reached before meeting a higher peak on either side) is at least
//     min_prominence of the range of E, and among peaks closer than min_separation_deg keeps
//     only the most prominent one (the dissertation's minimum distance w between peaks);
//  5. fits a Gaussian to each peak on the signal between its two valleys: weights
//     w_j = E_j - base, mean mu = sum w_j theta_j / sum w_j, sigma^2 = sum w_j (theta_j-mu)^2 / sum w_j;
//  6. classifies from the number of peaks and the angles between them:
//        1 peak -> dead end D; 2 peaks -> middle M when they are more than
//        m_vs_l_split_deg apart, else L; 3 -> T; 4 or more -> X (the 4 most prominent).
// All widths are in degrees, so the answer does not depend on the step size.
// No heap: the work arrays live on the stack (3 * kMaxJunctionSamples floats).
#pragma once

#include <array>
#include <cstdint>

#include "core/status.h"

namespace lrnav {

enum class JunctionType : uint8_t { dead_end, middle, l_junction, t_junction, cross };

// One letter per type: D, M, L, T, X.
const char* junction_letter(JunctionType t);

// What was wrong with the input when classify_junction fails (Status not ok).
enum class JunctionFault : uint8_t {
  none,
  bad_params,      // a parameter is out of range (see JunctionParams)
  bad_step,        // step_deg not finite or not in (0, 90]
  too_few_frames,  // fewer than JunctionParams::min_samples samples
  too_many_samples,  // more than kMaxJunctionSamples samples
  not_full_turn,   // n * step_deg is not 360 degrees within one step
  non_finite,      // an entropy sample is NaN or infinite
  flat_signal,     // the smoothed curve has no peak: nothing can be told open
};
const char* junction_fault_text(JunctionFault f);

inline constexpr int kMaxJunctionSamples = 1440;  // 0.25-degree steps at the finest
inline constexpr int kMaxJunctionPeaks = 8;

struct JunctionParams {
  float smooth_sigma_deg = 9.0f;      // Gaussian smoothing of the entropy curve
  float deriv_sigma_deg = 6.0f;       // width of the derivative-of-Gaussian kernel
  float min_separation_deg = 60.0f;   // w: peaks closer than this -> keep the strongest
  float min_prominence = 0.5f;        // fraction of the smoothed range a peak must rise
  float m_vs_l_split_deg = 135.0f;    // two peaks further apart than this -> M, else L
  int min_samples = 12;               // fewer samples than this -> too_few_frames
};

// A peak of the smoothed curve with its Gaussian fit; angles in [0, 360) from sample 0.
struct JunctionPeak {
  float deg = 0;          // position of the zero crossing of the derivative
  float height = 0;       // smoothed entropy at the peak (bits)
  float prominence = 0;   // height above the higher of its two valleys (bits)
  float mu_deg = 0;       // Gaussian fit between the valleys: mean ...
  float sigma_deg = 0;    // ... standard deviation ...
  float amplitude = 0;    // ... and height above the fit's base (bits)
  float left_valley_deg = 0;   // valley counter-clockwise of the peak
  float right_valley_deg = 0;  // valley clockwise of the peak
  bool accepted = false;  // counted as an open corridor
};

struct JunctionResult {
  JunctionType type = JunctionType::dead_end;
  int n_open = 0;                     // open directions, open_deg[0..n_open), ascending
  std::array<float, 4> open_deg{};    // degrees clockwise from sample 0, in [0, 360)
  std::array<JunctionPeak, kMaxJunctionPeaks> peaks{};  // candidates, most prominent first
  int n_peaks = 0;
  float confidence = 0;               // in [0, 1], see junction_classifier.cpp
  bool valid = false;
  JunctionFault fault = JunctionFault::none;
};

// Classifies one full clockwise turn of n entropy samples step_deg apart. On bad input
// returns Errc::invalid_argument with out.valid false and out.fault naming the problem;
// a curve without any peak gives Errc::not_supported and JunctionFault::flat_signal.
Status classify_junction(const float* entropy, int n, float step_deg, const JunctionParams& params,
                         JunctionResult& out);

}  // namespace lrnav
