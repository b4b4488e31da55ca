// SPDX-License-Identifier: MIT
// Rapid-perception gate (section 8.4). A frame whose whole-frame entropy H(V; I_t)
// (core/frame_entropy.h) differs from that of the last fully processed frame by less than
// threshold * H(V; I_1), I_1 the corridor's first frame, carries no news: the eight measures
// are skipped and the filter only predicts. The dissertation's threshold is 0.01 (it skips
// about 80% of the frames). The reference (first-frame and last-processed entropy) resets on
// a new corridor and after a turn: reset().
#pragma once

#include <cstdint>

#include "core/frame.h"

namespace lrnav {

// The rows whose entropy the per-frame path (Perception::process) gives the gate: every
// second row from 24 rows up (half the histogram's increments on a frame the gate skips;
// docs/performance.md for the gate decisions and the accuracy before and after), every row
// of smaller frames (too few pixels for a steady entropy).
template <int H>
inline constexpr int kGateRowStep = H >= 24 ? 2 : 1;

struct GateParams {
  bool enabled = true;       // false: every frame is processed
  float threshold = 0.01f;   // fraction of the corridor's first-frame entropy
  // Process at least every max_skips-th frame even when the entropy holds still (0: no
  // limit, the dissertation's behaviour), so the filter cannot coast for ever.
  uint16_t max_skips = 0;
};

enum class GateDecision : uint8_t { process, skip };

class Gate {
 public:
  Gate() = default;
  explicit Gate(const GateParams& p) : p_(p) {}

  // Decides on a frame whose entropy (bits) is already known. A processed frame becomes the
  // new reference. A non-finite entropy is always processed (the measures will reject it)
  // and never becomes a reference.
  GateDecision decide(float entropy_bits);
  // Computes the frame's entropy, then decide(). entropy_out receives it when not null.
  template <int W, int H>
  GateDecision decide(const Frame<W, H>& frame, float* entropy_out = nullptr);

  // New corridor or after a turn: the next frame is processed and becomes the first frame.
  void reset();
  void set_params(const GateParams& p) { p_ = p; }
  const GateParams& params() const { return p_; }

  bool has_reference() const { return has_reference_; }
  float first_entropy() const { return first_; }
  float reference_entropy() const { return reference_; }
  // |H - H_ref| / H_first of the last decision (0 when there was no reference).
  float last_change() const { return last_change_; }
  uint32_t processed() const { return processed_; }
  uint32_t skipped() const { return skipped_; }

 private:
  GateParams p_{};
  float first_ = 0.0f;
  float reference_ = 0.0f;
  float last_change_ = 0.0f;
  bool has_reference_ = false;
  uint16_t run_ = 0;  // consecutive skips
  uint32_t processed_ = 0;
  uint32_t skipped_ = 0;
};

}  // namespace lrnav
