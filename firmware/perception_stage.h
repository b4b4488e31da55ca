// SPDX-License-Identifier: MIT
// The perception pipeline as the controller sees it: a frame and its time in, one sample out.
// The production stage wraps core/perception.h (Perception<W,H>: the five orientation measures,
// the three distance measures and the heading filter of chapters 3-5); tests and tools may
// plug in their own (scripted percepts, the simulator's ground truth).
#pragma once

#include <cstdint>
#include <memory>

#include "core/calibration.h"
#include "core/frame.h"
#include "core/perception.h"
#include "core/status.h"

namespace lrnav::fw {

// The fields of core/perception.h's PerceptionOutput the controller uses.
struct PerceptionSample {
  bool valid = false;          // the frame was usable
  bool gated = false;          // rapid perception: frame too similar, estimates carried over
  bool heading_valid = false;
  float heading_deg = 0.0f;    // filtered; > 0 turned right of the corridor axis
  float heading_raw_deg = 0.0f;
  bool distance_valid = false;
  float distance_m = 0.0f;     // to the end of the corridor
  float entropy = 0.0f;        // frame entropy, bits
  bool lateral_valid = false;  // optional (wall-floor boundary, section 8.6)
  float lateral_m = 0.0f;      // > 0 right of the centre line
  float width_m = 0.0f;
};

class PerceptionStage {
 public:
  virtual ~PerceptionStage() = default;
  // t_us: capture time; speed_mps: measured forward speed (for the filter's prediction).
  virtual PerceptionSample process(const NavFrame& frame, int64_t t_us, float speed_mps) = 0;
  // A new corridor after a turn: forget the filter state and the gate's reference.
  virtual void reset() {}
  // Back on the same corridor's axis after a side probe: forget the heading, keep the
  // distance to the end (the production stage: Perception::reset_heading()).
  virtual void reset_heading() { reset(); }
  virtual const char* name() const = 0;
};

// The production stage over core/perception.h with its default configuration and the
// built-in 56 deg calibration (default_calibration()).
Status make_core_perception(std::unique_ptr<PerceptionStage>& out);
// The same with a given configuration and calibration (lrnav run: the configuration file's
// field of view, gate threshold and calibration file).
Status make_core_perception(std::unique_ptr<PerceptionStage>& out, const ::lrnav::PerceptionConfig& cfg,
                            const Calibration& cal);

}  // namespace lrnav::fw
