// SPDX-License-Identifier: MIT
// Entropy difference, section 4.3. See measure_entropy_diff.h.
#include "core/measure_entropy_diff.h"

#include <cmath>

#include "core/frame_entropy.h"
#include "core/frame_sizes.h"

namespace lrnav {

DistanceMeasure entropy_difference(float h_prev_bits, float h_cur_bits) {
  DistanceMeasure out;
  if (!std::isfinite(h_prev_bits) || !std::isfinite(h_cur_bits)) return out;
  out.value = h_prev_bits - h_cur_bits;
  out.valid = true;
  return out;
}

template <int W, int H>
DistanceMeasure measure_entropy_diff(const Frame<W, H>& prev, const Frame<W, H>& cur) {
  if (!distance_informative(prev) || !distance_informative(cur)) return {};
  return entropy_difference(frame_entropy_bits(prev), frame_entropy_bits(cur));
}

#define LRNAV_INSTANTIATE_ENTROPY_DIFF(W, H) \
  template DistanceMeasure measure_entropy_diff<W, H>(const Frame<W, H>&, const Frame<W, H>&);
LRNAV_FOR_EACH_FRAME_SIZE(LRNAV_INSTANTIATE_ENTROPY_DIFF)
#undef LRNAV_INSTANTIATE_ENTROPY_DIFF

}  // namespace lrnav
