// SPDX-License-Identifier: MIT
// A vision obstacle cue from the low-resolution frames (issue #10; the dissertation's future
// work, section 9.2: relative entropy as a cue for what is not corridor). The lower image
// region (the rows below the horizon that see the floor within a few metres) is compared
// with the expected floor: a 16-bin grey histogram q learned while the path is clear.
//
//   D(p || q) = sum_i p_i log2(p_i / q_i)        relative entropy of the region's histogram p
//
// A frame is "unusual" when D exceeds kl_threshold_bits; the obstacle is then located by the
// rows whose pixels fall into bins the floor rarely shows (q_i < novel_q), counted only inside
// the image of the robot's straight path (the trapezoid of half-width path_half_width_m on
// the floor: u - c_x within +-path_half_width_m (v - c_y) / h), so that things beside the
// path (boxes against a wall, a side corridor) do not count: the lowest such row
// (the nearest floor point where something stands) gives the free distance through the flat
// floor model d = h f / (v - c_y) (the same model as core/floor_homography.h). An object whose
// base is below the image (closer than the bottom row sees) makes the bottom row novel: the
// free distance is then that of the bottom row, an upper bound the safety layer treats as
// "at most this far". Detection needs `persist_frames` consecutive unusual frames.
//
// Cost per frame: one pass over the region (W x rows pixels: bin, count, per-row novelty),
// 16 table look-ups for sum c log2 c (core/nlog2n.h), and 16 log2 when the floor model learns:
// about 3 k instructions at 32x24 (tests/bench). No heap, no state beyond this object.
#pragma once

#include <array>
#include <cstdint>

#include "core/frame.h"

namespace lrnav {

struct ObstacleCueConfig {
  float hfov_deg = 56.0f;
  float camera_height_m = 0.45f;
  float camera_ahead_of_front_m = -0.10f;  // camera position minus the footprint's front edge
  float region_top = 0.66f;                 // first row of the region, as a fraction of H
  float kl_threshold_bits = 0.60f;
  float novel_q = 0.01f;                    // bins rarer than this in the floor model are novel
  float row_fraction = 0.20f;               // a row with this share of novel path pixels is occupied
  float path_half_width_m = 0.45f;          // half the footprint's width plus 0.2 m
  float learn_rate = 0.05f;                 // floor model update per clear frame
  int persist_frames = 2;
};

struct ObstacleCueOutput {
  bool valid = false;      // the floor model is ready
  bool detected = false;
  float kl_bits = 0.0f;
  float free_m = 0.0f;     // from the footprint's front to the nearest occupied floor row
  int row = -1;            // that row, -1 if none
};

// Who tells the floor model when it may learn from a frame.
enum class FloorTeacher : uint8_t {
  self,           // no outside opinion: learn from the frames the cue itself finds clear
  outside_clear,  // another sensor (the sonars) sees the region's floor free: learn, whatever the cue sees
  outside_busy,   // another sensor sees something within the region, or cannot tell: do not learn
};

template <int W, int H>
class ObstacleCue {
 public:
  static constexpr int kBins = 16;
  void init(const ObstacleCueConfig& cfg);
  void reset();
  // teacher: whether the floor model may adapt to this frame. outside_clear lets a model that
  // has drifted (or was learned from a wall) recover: with only self-teaching a model that
  // finds every frame novel never learns again.
  ObstacleCueOutput update(const Frame<W, H>& f, FloorTeacher teacher);
  // Floor distance (metres from the footprint's front) seen at the lower edge of row y.
  float row_free_m(int y) const;
  // The far edge of the region: the floor distance of its top row. An outside sensor must see
  // the path free at least this far for outside_clear.
  float region_far_m() const { return row_free_m(top_ - 1); }
  const ObstacleCueConfig& config() const { return cfg_; }

 private:
  ObstacleCueConfig cfg_{};
  std::array<float, kBins> q_{};
  std::array<float, kBins> log2q_{};
  bool ready_ = false;
  int unusual_run_ = 0;
  int top_ = H - 1;
  float focal_px_ = 1.0f;
};

}  // namespace lrnav
