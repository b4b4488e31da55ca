// SPDX-License-Identifier: MIT
// Jeffrey divergence, eq. 4.2. See measure_jeffrey.h.
#include "core/measure_jeffrey.h"

#include "core/frame_sizes.h"
#include "core/nlog2n.h"

namespace lrnav {

static_assert(64 * 48 + 1 <= kNLog2NMax, "log2(count + 1) must come from the table");

DistanceMeasure jeffrey_divergence(const FrameHistogram& p, const FrameHistogram& q) {
  DistanceMeasure out;
  if (p.total == 0 || p.total != q.total) return out;
  float s = 0.0f;
  for (int v = 0; v < FrameHistogram::kBins; ++v) {
    const uint32_t a = p.count[v];
    const uint32_t b = q.count[v];
    if (a == b) continue;
    const float d = static_cast<float>(static_cast<int>(a) - static_cast<int>(b));
    s += d * (log2_count(a + 1) - log2_count(b + 1));
  }
  out.value = s / static_cast<float>(p.total + FrameHistogram::kBins);
  out.valid = true;
  return out;
}

template <int W, int H>
DistanceMeasure measure_jeffrey(const Frame<W, H>& prev, const Frame<W, H>& cur) {
  if (!distance_informative(prev) || !distance_informative(cur)) return {};
  return jeffrey_divergence(frame_histogram(prev), frame_histogram(cur));
}

#define LRNAV_INSTANTIATE_JEFFREY(W, H) \
  template DistanceMeasure measure_jeffrey<W, H>(const Frame<W, H>&, const Frame<W, H>&);
LRNAV_FOR_EACH_FRAME_SIZE(LRNAV_INSTANTIATE_JEFFREY)
#undef LRNAV_INSTANTIATE_JEFFREY

}  // namespace lrnav
