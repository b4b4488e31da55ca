// SPDX-License-Identifier: MIT
#include "core/junction_classifier.h"

#include <algorithm>
#include <cmath>

namespace lrnav {
namespace {

constexpr int kMaxCandidates = kMaxJunctionSamples / 2;
constexpr int kMaxKernelRadius = kMaxJunctionSamples;

float wrap360(float a) {
  float r = std::fmod(a, 360.0f);
  if (r < 0.0f) r += 360.0f;
  if (r >= 360.0f) r -= 360.0f;
  return r;
}

// Smallest angle between two directions, in [0, 180].
float circ_dist(float a, float b) {
  const float d = std::fabs(wrap360(a - b));
  return d > 180.0f ? 360.0f - d : d;
}

int wrap_index(int i, int n) {
  const int r = i % n;
  return r < 0 ? r + n : r;
}

// out_i = sum_k w_k in_{i+k} over k = -R..R on the circle, with
//   w_k = exp(-k^2 / (2 s^2))       (order 0, normalised to sum 1)
//   w_k = k exp(-k^2 / (2 s^2))     (order 1: derivative of Gaussian, up to a positive factor)
// s in samples; s == 0 copies (order 0) or takes the central difference (order 1).
void circular_gauss(const float* in, int n, float s, int order, float* out) {
  if (s <= 0.0f) {
    for (int i = 0; i < n; ++i) {
      out[i] = order == 0 ? in[i] : 0.5f * (in[wrap_index(i + 1, n)] - in[wrap_index(i - 1, n)]);
    }
    return;
  }
  const int radius = std::min(kMaxKernelRadius, static_cast<int>(std::ceil(3.0f * s)));
  std::array<float, 2 * kMaxKernelRadius + 1> w{};
  float norm = 0.0f;
  for (int k = -radius; k <= radius; ++k) {
    const float fk = static_cast<float>(k);
    const float g = std::exp(-fk * fk / (2.0f * s * s));
    w[static_cast<size_t>(k + radius)] = order == 0 ? g : fk * g;
    norm += order == 0 ? g : fk * fk * g;  // order 1: unit response to a unit-slope ramp
  }
  for (int i = 0; i < n; ++i) {
    float acc = 0.0f;
    for (int k = -radius; k <= radius; ++k) acc += w[static_cast<size_t>(k + radius)] * in[wrap_index(i + k, n)];
    out[i] = acc / norm;
  }
}

struct Candidate {
  float pos = 0;  // fractional sample index in [0, n)
  float height = 0;
  float prominence = 0;
};

// Topographic prominence of the peak at sample p: its height above the higher of the two
// lowest points met walking each way round the circle before reaching a higher sample.
float prominence_at(const float* e, int n, int p) {
  const float h = e[p];
  float min_left = h, min_right = h;
  for (int step = 1; step < n; ++step) {
    const float v = e[wrap_index(p - step, n)];
    if (v > h) break;
    min_left = std::min(min_left, v);
  }
  for (int step = 1; step < n; ++step) {
    const float v = e[wrap_index(p + step, n)];
    if (v > h) break;
    min_right = std::min(min_right, v);
  }
  return h - std::max(min_left, min_right);
}

// Sample index of the minimum of e on the clockwise arc strictly between samples a and b
// (the whole circle but a when a == b).
int arc_argmin(const float* e, int n, int a, int b) {
  int len = wrap_index(b - a, n);
  if (len == 0) len = n;
  int best = wrap_index(a + 1, n);
  for (int step = 1; step < len; ++step) {
    const int j = wrap_index(a + step, n);
    if (e[j] < e[best]) best = j;
  }
  return best;
}

bool params_ok(const JunctionParams& p) {
  auto in = [](float v, float lo, float hi) { return std::isfinite(v) && v >= lo && v <= hi; };
  return in(p.smooth_sigma_deg, 0.0f, 90.0f) && in(p.deriv_sigma_deg, 0.0f, 90.0f) &&
         in(p.min_separation_deg, 0.0f, 180.0f) && in(p.min_prominence, 0.0f, 0.99f) &&
         in(p.m_vs_l_split_deg, 90.0f, 180.0f) && p.min_samples >= 4 &&
         p.min_samples <= kMaxJunctionSamples;
}

Status fail(JunctionResult& out, JunctionFault f, Errc code = Errc::invalid_argument) {
  out.valid = false;
  out.fault = f;
  return code;
}

// How far the gaps between the open directions are from the ideal pattern of the type
// (mean absolute deviation in degrees). Angles ascending in [0, 360).
float pattern_deviation(JunctionType t, const std::array<float, 4>& a, int n) {
  std::array<float, 4> gap{};
  for (int i = 0; i < n; ++i) gap[static_cast<size_t>(i)] = wrap360(a[static_cast<size_t>((i + 1) % n)] - a[static_cast<size_t>(i)]);
  switch (t) {
    case JunctionType::dead_end: return 0.0f;
    case JunctionType::middle: return std::fabs(circ_dist(a[0], a[1]) - 180.0f);
    case JunctionType::l_junction: return std::fabs(circ_dist(a[0], a[1]) - 90.0f);
    case JunctionType::t_junction: {
      if (gap[0] > gap[1]) std::swap(gap[0], gap[1]);
      if (gap[1] > gap[2]) std::swap(gap[1], gap[2]);
      if (gap[0] > gap[1]) std::swap(gap[0], gap[1]);
      return (std::fabs(gap[0] - 90.0f) + std::fabs(gap[1] - 90.0f) + std::fabs(gap[2] - 180.0f)) / 3.0f;
    }
    case JunctionType::cross: {
      float s = 0.0f;
      for (int i = 0; i < 4; ++i) s += std::fabs(gap[static_cast<size_t>(i)] - 90.0f);
      return s / 4.0f;
    }
  }
  return 0.0f;
}

}  // namespace

const char* junction_letter(JunctionType t) {
  switch (t) {
    case JunctionType::dead_end: return "D";
    case JunctionType::middle: return "M";
    case JunctionType::l_junction: return "L";
    case JunctionType::t_junction: return "T";
    case JunctionType::cross: return "X";
  }
  return "?";
}

const char* junction_fault_text(JunctionFault f) {
  switch (f) {
    case JunctionFault::none: return "no fault";
    case JunctionFault::bad_params: return "a junction parameter is out of range";
    case JunctionFault::bad_step: return "the step between frames must be a finite angle in (0, 90] degrees";
    case JunctionFault::too_few_frames: return "too few frames for a 360-degree rotation";
    case JunctionFault::too_many_samples: return "more samples than the classifier holds (1440)";
    case JunctionFault::not_full_turn: return "the frames do not make one full turn (frames x step must be 360 degrees)";
    case JunctionFault::non_finite: return "an entropy sample is not a finite number";
    case JunctionFault::flat_signal: return "the entropy curve is flat: no open direction can be told";
  }
  return "unknown fault";
}

Status classify_junction(const float* entropy, int n, float step_deg, const JunctionParams& params,
                         JunctionResult& out) {
  out = JunctionResult{};
  if (!params_ok(params)) return fail(out, JunctionFault::bad_params);
  if (!std::isfinite(step_deg) || step_deg <= 0.0f || step_deg > 90.0f) return fail(out, JunctionFault::bad_step);
  if (entropy == nullptr || n < params.min_samples) return fail(out, JunctionFault::too_few_frames);
  if (n > kMaxJunctionSamples) return fail(out, JunctionFault::too_many_samples);
  if (std::fabs(static_cast<float>(n) * step_deg - 360.0f) > 0.5f * step_deg + 1e-3f) {
    return fail(out, JunctionFault::not_full_turn);
  }
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(entropy[i])) return fail(out, JunctionFault::non_finite);
  }

  // 1-2: smoothing and derivative of Gaussian, widths converted from degrees to samples.
  std::array<float, kMaxJunctionSamples> smooth{};
  std::array<float, kMaxJunctionSamples> deriv{};
  circular_gauss(entropy, n, params.smooth_sigma_deg / step_deg, 0, smooth.data());
  circular_gauss(smooth.data(), n, params.deriv_sigma_deg / step_deg, 1, deriv.data());
  const float* e = smooth.data();
  float lo = e[0], hi = e[0];
  for (int i = 1; i < n; ++i) {
    lo = std::min(lo, e[i]);
    hi = std::max(hi, e[i]);
  }
  const float range = hi - lo;
  if (!(range > 1e-6f)) return fail(out, JunctionFault::flat_signal, Errc::not_supported);

  // 3: zero crossings + to - of the derivative.
  std::array<Candidate, kMaxCandidates> cand{};
  int nc = 0;
  for (int i = 0; i < n && nc < kMaxCandidates; ++i) {
    const float d0 = deriv[static_cast<size_t>(i)];
    const float d1 = deriv[static_cast<size_t>(wrap_index(i + 1, n))];
    if (!(d0 > 0.0f && d1 <= 0.0f)) continue;
    const float frac = d0 / (d0 - d1);
    // The derivative is of a further-smoothed curve: climb E to its own local maximum.
    int p = e[wrap_index(i + 1, n)] > e[i] ? wrap_index(i + 1, n) : i;
    for (int guard = 0; guard < n; ++guard) {
      const int l = wrap_index(p - 1, n), r = wrap_index(p + 1, n);
      if (e[l] > e[p] && e[l] >= e[r]) {
        p = l;
      } else if (e[r] > e[p]) {
        p = r;
      } else {
        break;
      }
    }
    Candidate& c = cand[static_cast<size_t>(nc++)];
    c.pos = std::fmod(static_cast<float>(i) + frac, static_cast<float>(n));
    c.height = e[p];
    c.prominence = prominence_at(e, n, p);
  }
  if (nc == 0) return fail(out, JunctionFault::flat_signal, Errc::not_supported);

  // 4: strongest first; minimum separation; prominence threshold.
  std::sort(cand.begin(), cand.begin() + nc,
            [](const Candidate& a, const Candidate& b) { return a.prominence > b.prominence; });
  const float min_prom = params.min_prominence * range;
  float strongest_rejected = 0.0f;
  for (int i = 0; i < nc; ++i) {
    const Candidate& c = cand[static_cast<size_t>(i)];
    const float deg = wrap360(c.pos * step_deg);
    bool near_stronger = false;
    for (int k = 0; k < out.n_peaks; ++k) {
      if (circ_dist(deg, out.peaks[static_cast<size_t>(k)].deg) < params.min_separation_deg) near_stronger = true;
    }
    if (near_stronger) continue;
    int n_acc = 0;
    for (int k = 0; k < out.n_peaks; ++k) n_acc += out.peaks[static_cast<size_t>(k)].accepted ? 1 : 0;
    const bool accept = c.prominence >= min_prom && n_acc < 4;
    if (!accept) strongest_rejected = std::max(strongest_rejected, c.prominence);
    if (out.n_peaks < kMaxJunctionPeaks) {
      JunctionPeak& pk = out.peaks[static_cast<size_t>(out.n_peaks++)];
      pk.deg = deg;
      pk.height = c.height;
      pk.prominence = c.prominence;
      pk.accepted = accept;
    }
  }

  // Accepted peaks in angular order.
  std::array<int, 4> order{};
  int na = 0;
  for (int k = 0; k < out.n_peaks; ++k) {
    if (out.peaks[static_cast<size_t>(k)].accepted) order[static_cast<size_t>(na++)] = k;
  }
  for (int i = 1; i < na; ++i) {  // insertion sort: at most 4 entries
    for (int j = i; j > 0 && out.peaks[static_cast<size_t>(order[static_cast<size_t>(j)])].deg <
                                 out.peaks[static_cast<size_t>(order[static_cast<size_t>(j - 1)])].deg; --j) {
      std::swap(order[static_cast<size_t>(j)], order[static_cast<size_t>(j - 1)]);
    }
  }

  // 5: valleys between consecutive accepted peaks and a Gaussian fit between them.
  auto sample_of = [&](float deg) { return wrap_index(static_cast<int>(std::lround(deg / step_deg)), n); };
  std::array<int, 4> valley{};  // valley[i]: between accepted peak i and i+1 (clockwise)
  for (int i = 0; i < na; ++i) {
    const int a = sample_of(out.peaks[static_cast<size_t>(order[static_cast<size_t>(i)])].deg);
    const int b = sample_of(out.peaks[static_cast<size_t>(order[static_cast<size_t>((i + 1) % na)])].deg);
    valley[static_cast<size_t>(i)] = arc_argmin(e, n, a, b);
  }
  for (int i = 0; i < na; ++i) {
    JunctionPeak& pk = out.peaks[static_cast<size_t>(order[static_cast<size_t>(i)])];
    const int lv = valley[static_cast<size_t>((i + na - 1) % na)];
    const int rv = valley[static_cast<size_t>(i)];
    pk.left_valley_deg = wrap360(static_cast<float>(lv) * step_deg);
    pk.right_valley_deg = wrap360(static_cast<float>(rv) * step_deg);
    const float base = std::max(e[lv], e[rv]);
    int len = wrap_index(rv - lv, n);
    if (len == 0) len = n;
    double sw = 0.0, swx = 0.0, swxx = 0.0;
    for (int step = 0; step <= len; ++step) {
      const int j = wrap_index(lv + step, n);
      const float w = e[j] - base;
      if (w <= 0.0f) continue;
      float rel = wrap360(static_cast<float>(j) * step_deg - pk.deg);
      if (rel > 180.0f) rel -= 360.0f;
      sw += w;
      swx += static_cast<double>(w) * rel;
      swxx += static_cast<double>(w) * rel * rel;
    }
    if (sw > 0.0) {
      const double mu = swx / sw;
      pk.mu_deg = wrap360(pk.deg + static_cast<float>(mu));
      pk.sigma_deg = static_cast<float>(std::sqrt(std::max(0.0, swxx / sw - mu * mu)));
    } else {
      pk.mu_deg = pk.deg;
    }
    pk.amplitude = pk.height - base;
  }

  // 6: classification and confidence.
  out.n_open = na;
  for (int i = 0; i < na; ++i) out.open_deg[static_cast<size_t>(i)] = out.peaks[static_cast<size_t>(order[static_cast<size_t>(i)])].deg;
  switch (na) {
    case 1: out.type = JunctionType::dead_end; break;
    case 2:
      out.type = circ_dist(out.open_deg[0], out.open_deg[1]) > params.m_vs_l_split_deg ? JunctionType::middle
                                                                                        : JunctionType::l_junction;
      break;
    case 3: out.type = JunctionType::t_junction; break;
    default: out.type = JunctionType::cross; break;
  }
  float weakest = out.peaks[static_cast<size_t>(order[0])].prominence;
  for (int i = 1; i < na; ++i) weakest = std::min(weakest, out.peaks[static_cast<size_t>(order[static_cast<size_t>(i)])].prominence);
  const float margin = std::clamp((weakest - strongest_rejected) / weakest, 0.0f, 1.0f);
  const float fit = std::clamp(1.0f - pattern_deviation(out.type, out.open_deg, na) / 45.0f, 0.0f, 1.0f);
  out.confidence = margin * fit;
  out.valid = true;
  out.fault = JunctionFault::none;
  return {};
}

}  // namespace lrnav
