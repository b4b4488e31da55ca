// SPDX-License-Identifier: MIT
// Rapid-perception gate, section 8.4. See gate.h.
#include "core/gate.h"

#include <cmath>

#include "core/frame_entropy.h"
#include "core/frame_sizes.h"

namespace lrnav {

GateDecision Gate::decide(float entropy_bits) {
  last_change_ = 0.0f;
  if (!std::isfinite(entropy_bits)) {
    ++processed_;
    run_ = 0;
    return GateDecision::process;
  }
  if (p_.enabled && has_reference_) {
    const float change = std::fabs(entropy_bits - reference_);
    // A first frame of zero entropy (black) gives no scale: then any change is news.
    last_change_ = first_ > 0.0f ? change / first_ : (change > 0.0f ? 1.0f : 0.0f);
    const bool limit = p_.max_skips != 0 && run_ >= p_.max_skips;
    if (first_ > 0.0f && change < p_.threshold * first_ && !limit) {
      ++run_;
      ++skipped_;
      return GateDecision::skip;
    }
  }
  if (!has_reference_ || !(first_ > 0.0f)) first_ = entropy_bits;
  reference_ = entropy_bits;
  has_reference_ = true;
  run_ = 0;
  ++processed_;
  return GateDecision::process;
}

template <int W, int H>
GateDecision Gate::decide(const Frame<W, H>& frame, float* entropy_out) {
  const float h = frame_entropy_bits(frame);
  if (entropy_out != nullptr) *entropy_out = h;
  return decide(h);
}

void Gate::reset() {
  first_ = 0.0f;
  reference_ = 0.0f;
  last_change_ = 0.0f;
  has_reference_ = false;
  run_ = 0;
}

#define LRNAV_INSTANTIATE_GATE(W, H) template GateDecision Gate::decide<W, H>(const Frame<W, H>&, float*);
LRNAV_FOR_EACH_FRAME_SIZE(LRNAV_INSTANTIATE_GATE)
#undef LRNAV_INSTANTIATE_GATE

}  // namespace lrnav
