// SPDX-License-Identifier: MIT
#include "core/obstacle_cue.h"

#include <algorithm>
#include <cmath>

#include "core/frame_sizes.h"
#include "core/nlog2n.h"

namespace lrnav {
namespace {
constexpr float kDegToRad = 0.017453292519943295f;
constexpr float kMinQ = 1e-3f;
}  // namespace

template <int W, int H>
void ObstacleCue<W, H>::init(const ObstacleCueConfig& cfg) {
  cfg_ = cfg;
  const int top = static_cast<int>(std::lround(cfg_.region_top * static_cast<float>(H)));
  top_ = std::clamp(top, H / 2 + 1, H - 1);
  focal_px_ = 0.5f * static_cast<float>(W) / std::tan(0.5f * cfg_.hfov_deg * kDegToRad);
  reset();
}

template <int W, int H>
void ObstacleCue<W, H>::reset() {
  q_.fill(1.0f / kBins);
  log2q_.fill(-4.0f);
  ready_ = false;
  unusual_run_ = 0;
}

template <int W, int H>
float ObstacleCue<W, H>::row_free_m(int y) const {
  const float cy = 0.5f * static_cast<float>(H - 1);
  const float below = static_cast<float>(y) + 0.5f - cy;  // lower edge of the row
  if (below <= 0.0f) return 1e3f;
  return cfg_.camera_height_m * focal_px_ / below + cfg_.camera_ahead_of_front_m;
}

template <int W, int H>
ObstacleCueOutput ObstacleCue<W, H>::update(const Frame<W, H>& f, FloorTeacher teacher) {
  constexpr int kRowsMax = H;
  std::array<uint16_t, kBins> count{};
  std::array<uint8_t, static_cast<size_t>(W * kRowsMax)> bin_of{};
  const int rows = H - top_;
  const int n = W * rows;
  for (int y = top_; y < H; ++y) {
    const uint8_t* r = f.row(y);
    uint8_t* b = bin_of.data() + (y - top_) * W;
    for (int x = 0; x < W; ++x) {
      const uint8_t k = static_cast<uint8_t>(r[x] >> 4);
      b[x] = k;
      ++count[k];
    }
  }
  ObstacleCueOutput out;
  if (!ready_) {
    for (int i = 0; i < kBins; ++i) {
      q_[static_cast<size_t>(i)] = std::max(kMinQ, static_cast<float>(count[static_cast<size_t>(i)]) / static_cast<float>(n));
      log2q_[static_cast<size_t>(i)] = std::log2(q_[static_cast<size_t>(i)]);
    }
    ready_ = true;
    out.valid = true;
    out.free_m = row_free_m(H - 1);
    return out;
  }
  // D = (1/N) sum c log2 c - log2 N - (1/N) sum c log2 q.
  float sum_clogc = 0.0f, sum_clogq = 0.0f;
  for (int i = 0; i < kBins; ++i) {
    const uint32_t c = count[static_cast<size_t>(i)];
    sum_clogc += nlog2n(c);
    sum_clogq += static_cast<float>(c) * log2q_[static_cast<size_t>(i)];
  }
  const float inv_n = 1.0f / static_cast<float>(n);
  const float kl = std::max(0.0f, (sum_clogc - sum_clogq) * inv_n - std::log2(static_cast<float>(n)));
  out.valid = true;
  out.kl_bits = kl;
  out.free_m = row_free_m(H - 1) + 10.0f;  // nothing seen: beyond the region
  const bool unusual = kl >= cfg_.kl_threshold_bits;
  int occupied = -1;
  if (unusual) {
    const float cy = 0.5f * static_cast<float>(H - 1), cx = 0.5f * static_cast<float>(W - 1);
    for (int y = H - 1; y >= top_ && occupied < 0; --y) {
      const float half = cfg_.path_half_width_m * (static_cast<float>(y) - cy) / cfg_.camera_height_m;
      const int x0 = std::max(0, static_cast<int>(std::ceil(cx - half)));
      const int x1 = std::min(W - 1, static_cast<int>(std::floor(cx + half)));
      if (x1 < x0) continue;
      const int need = std::max(2, static_cast<int>(std::lround(cfg_.row_fraction * static_cast<float>(x1 - x0 + 1))));
      const uint8_t* b = bin_of.data() + (y - top_) * W;
      int novel = 0;
      for (int x = x0; x <= x1; ++x) novel += q_[b[x]] < cfg_.novel_q ? 1 : 0;
      if (novel >= need) occupied = y;
    }
  }
  unusual_run_ = occupied >= 0 ? unusual_run_ + 1 : 0;
  if (unusual_run_ >= cfg_.persist_frames) {
    out.detected = true;
    out.row = occupied;
    out.free_m = row_free_m(occupied);
  }
  const bool learn = teacher == FloorTeacher::outside_clear || (teacher == FloorTeacher::self && occupied < 0);
  if (learn) {
    const float a = std::clamp(cfg_.learn_rate, 0.0f, 1.0f);
    for (int i = 0; i < kBins; ++i) {
      float& q = q_[static_cast<size_t>(i)];
      q = std::max(kMinQ, (1.0f - a) * q + a * static_cast<float>(count[static_cast<size_t>(i)]) * inv_n);
      log2q_[static_cast<size_t>(i)] = std::log2(q);
    }
  }
  return out;
}

#define LRNAV_INSTANTIATE(W, H) template class ObstacleCue<W, H>;
LRNAV_FOR_EACH_FRAME_SIZE(LRNAV_INSTANTIATE)
#undef LRNAV_INSTANTIATE

}  // namespace lrnav
