// SPDX-License-Identifier: MIT
#include "core/measure_symmetry.h"

#include "core/frame_sizes.h"
#include "core/histogram.h"
#include "core/joint_histogram.h"
#include "core/quantise.h"

namespace lrnav {

namespace {
// The mutual information of left/right pairs for the axes of one parity, from the cells of
// sixteen axes a vector. Axis j = l + r for the pair (l, r): even j = 2a (whole pixel), odd j
// (half pixel). Scored axes of one parity, t = 0, 1, ...: whole a = K + t (t < W - 2K), half
// l0 = K - 1 + t (t <= W - 2K). Pair k of axis t: left column K - 1 - k + t, right
// K + 1 + k + t (whole) or K + k + t (half): for a fixed (k, row) both columns advance with
// t, so the cells of one pair for sixteen axes are one vector OR of two shifted row loads.
template <int W, int H>
class SymmetryAxes {
 public:
  static constexpr int K = symmetry_half_width(W);
  static constexpr int kPairs = K * H;
  static constexpr int kAxes = W - 2 * K + 1;  // of the half-pixel parity; one fewer whole-pixel
  static constexpr int kVec = (kAxes + 15) / 16;
  static constexpr int kLanes = 16 * kVec;
  static_assert(kSymmetryBins == 8, "Joint8x8: 8 x 8 cells");
  static_assert(kPairs <= kNLog2NMax, "counts index the n log2 n table directly");
  static_assert(kAxes >= 1, "frame too narrow for K pairs");
  using Joint = Joint8x8<joint_count_t<kPairs>>;
  using u8x16 = uint8_t __attribute__((vector_size(16)));
  // The quantised frame q (the right pixel of a pair) and q * 8 (the left one); the 16-byte
  // loads of the last rows reach kLanes + 2K bytes past the frame, into the padding.
  static_assert(kLanes + 2 * K <= QuantisedFrame<W, H>::kPad, "loads stay inside the padding");

  explicit SymmetryAxes(const QuantisedFrame<W, H>& qf) : qr_(qf.q.data()) {
    for (int i = 0; i < static_cast<int>(ql_.size()); i += 16) {
      u8x16 v;
      __builtin_memcpy(&v, qr_ + i, sizeof v);
      v <<= 3;
      __builtin_memcpy(ql_.data() + i, &v, sizeof v);
    }
    for (float& w : wsum_) w = -1.0f;
  }

  static constexpr int axes(int parity) { return parity == 0 ? kAxes - 1 : kAxes; }
  static constexpr int index(int parity, int t) { return parity == 0 ? 2 * (K + t) : 2 * (K - 1 + t) + 1; }

  // cell[k * H + y][t]: the joint cell (left level * 8 + right level) of pair k in row y.
  void cells(int parity) {
    for (int k = 0; k < K; ++k) {
      const int lb = K - 1 - k, rb = parity == 0 ? K + 1 + k : K + k;
#pragma GCC unroll 8
      for (int y = 0; y < H; ++y) {
        const uint8_t* rowl = ql_.data() + y * W;
        const uint8_t* rowr = qr_ + y * W;
#pragma GCC unroll 4
        for (int v = 0; v < kVec; ++v) {
          u8x16 l, r;
          __builtin_memcpy(&l, rowl + lb + 16 * v, sizeof l);
          __builtin_memcpy(&r, rowr + rb + 16 * v, sizeof r);
          const u8x16 c = l | r;
          __builtin_memcpy(cell_[static_cast<size_t>(k * H + y)].data() + 16 * v, &c, sizeof c);
        }
      }
    }
  }

  // Sum over the pairs of every kSadRowStep-th row of |left level - right level| for every
  // axis t of a parity (lanes past the parity's axes are garbage): a cheap screen for mirror
  // symmetry.
  static constexpr int kSadRowStep = H >= 24 ? 2 : 1;
  void sad(int parity, std::array<uint16_t, kLanes>& out) const {
    using u16x8 = uint16_t __attribute__((vector_size(16)));
    u16x8 acc[2 * kVec] = {};
    constexpr int kRows = 32;  // rows summed in byte lanes before widening (32 * 7 <= 255)
    static_assert(kSymmetryBins * kRows <= 256, "byte sums of |left - right| do not overflow");
    for (int k = 0; k < K; ++k) {
      const int lb = K - 1 - k, rb = parity == 0 ? K + 1 + k : K + k;
      for (int y0 = 0; y0 < H; y0 += kRows) {
        const int y1 = y0 + kRows < H ? y0 + kRows : H;
#pragma GCC unroll 4
        for (int v = 0; v < kVec; ++v) {
          u8x16 a{};
#pragma GCC unroll 8
          for (int y = y0; y < y1; y += kSadRowStep) {
            u8x16 l, r;
            __builtin_memcpy(&l, qr_ + y * W + lb + 16 * v, sizeof l);
            __builtin_memcpy(&r, qr_ + y * W + rb + 16 * v, sizeof r);
            a += (l > r ? l : r) - (l < r ? l : r);
          }
          const u8x16 z{};
          acc[2 * v] += reinterpret_cast<u16x8>(
              __builtin_shufflevector(a, z, 0, 16, 1, 17, 2, 18, 3, 19, 4, 20, 5, 21, 6, 22, 7, 23));
          acc[2 * v + 1] += reinterpret_cast<u16x8>(
              __builtin_shufflevector(a, z, 8, 24, 9, 25, 10, 26, 11, 27, 12, 28, 13, 29, 14, 30, 15, 31));
        }
      }
    }
    __builtin_memcpy(out.data(), acc, sizeof acc);
  }

  // MI of axis t of the parity whose cells() were made last.
  float score(int parity, int t) {
    Joint joint{};
    const uint8_t* c = cell_[0].data() + t;
#pragma GCC unroll 48
    for (int i = 0; i < kPairs; ++i) ++joint.c[c[i * kLanes]];
    // The marginals are the histograms of the K-column windows left and right of the axis;
    // a window is the left one of two axes and the right one of two others, so its
    // n log2 n sum is taken once (from whichever joint meets it first: the same counts,
    // summed in the same order).
    const int ls = t, rs = parity == 0 ? K + 1 + t : K + t;
    if (wsum_[ls] < 0.0f) wsum_[ls] = joint_rows_nlog2n(joint);
    if (wsum_[rs] < 0.0f) wsum_[rs] = joint_cols_nlog2n(joint);
    const float sl = wsum_[ls], sr = wsum_[rs];
    const float sj = joint_sum_nlog2n(joint);
    // H(L) + H(R) - H(L, R) with H = log2 N - (1 / N) sum n log2 n; each entropy clamped at
    // zero as entropy_bits does.
    const float hl = log2n_ - sl / np_, hrr = log2n_ - sr / np_, hj = log2n_ - sj / np_;
    const float mi = (hl > 0.0f ? hl : 0.0f) + (hrr > 0.0f ? hrr : 0.0f) - (hj > 0.0f ? hj : 0.0f);
    return mi > 0.0f ? mi : 0.0f;
  }

 private:
  const uint8_t* qr_;
  alignas(16) std::array<uint8_t, W * H + QuantisedFrame<W, H>::kPad> ql_;
  alignas(16) std::array<std::array<uint8_t, kLanes>, kPairs> cell_;
  // n log2 n sum of the histogram of the window of K columns starting at column c (< 0: not
  // yet known).
  std::array<float, W - K + 1> wsum_;
  const float log2n_ = log2_count(static_cast<uint32_t>(kPairs));
  const float np_ = static_cast<float>(kPairs);
};

// Axes too close to the border for K pairs: whole a < K or a > W - 1 - K, half l0 < K - 1
// or l0 > W - 1 - K. They get -1.
template <int W>
void mark_border_axes(std::array<float, 2 * W>& out) {
  constexpr int K = symmetry_half_width(W);
  for (int j = 0; j < 2 * K - 1; ++j) out[static_cast<size_t>(j)] = -1.0f;
  for (int j = 2 * (W - K); j < 2 * W - 1; ++j) out[static_cast<size_t>(j)] = -1.0f;
}
}  // namespace

template <int W, int H>
int symmetry_profile(const QuantisedFrame<W, H>& qf, std::array<float, 2 * W>& out) {
  using Axes = SymmetryAxes<W, H>;
  Axes ax(qf);
  mark_border_axes<W>(out);
  for (int parity = 0; parity < 2; ++parity) {
    ax.cells(parity);
    for (int t = 0; t < Axes::axes(parity); ++t) out[static_cast<size_t>(Axes::index(parity, t))] = ax.score(parity, t);
  }
  return 2 * W - 1;
}

template <int W, int H>
ColumnEstimate measure_symmetry(const QuantisedFrame<W, H>& qf, const FrameStats& st) {
  ColumnEstimate e;
  if (!informative(st)) return e;
  using Axes = SymmetryAxes<W, H>;
  constexpr int K = Axes::K;
  constexpr int n = 2 * W - 1;
  constexpr int j0 = 2 * K - 1, j1 = 2 * (W - K) - 1;  // the scored axes j0 .. j1
  // Not every axis is scored (docs/algorithms/heading.md, "Cost"): the MI at every eighth
  // axis (its mean is the confidence's, as over the whole profile), at the kScreened axes
  // whose mirrored levels differ least (sum of |left - right| over the pairs: an exact
  // mirror is 0 there however narrow its peak), and next to each of those (the parabola);
  // the peak is the largest MI scored. 49 axes -> about 15 at 32x24.
  constexpr int kScreened = 3;
  constexpr int kGrid = 8;
  std::array<float, 2 * W> prof;
  prof.fill(-1.0f);
  std::array<bool, 2 * W> want{};
  for (int j = j0; j <= j1; j += kGrid) want[static_cast<size_t>(j)] = true;
  Axes ax(qf);
  {
    std::array<uint16_t, Axes::kLanes> sad0, sad1;
    ax.sad(0, sad0);
    ax.sad(1, sad1);
    std::array<int, kScreened> pick;
    std::array<int, kScreened> pv;
    pick.fill(-1);
    pv.fill(1 << 30);
    for (int j = j0; j <= j1; ++j) {
      const int v = (j & 1) == 0 ? sad0[static_cast<size_t>(j / 2 - K)] : sad1[static_cast<size_t>((j - 1) / 2 - (K - 1))];
      // Insert into the kScreened smallest (ties: the first axis).
      for (int c = 0; c < kScreened; ++c) {
        if (v < pv[static_cast<size_t>(c)]) {
          for (int d = kScreened - 1; d > c; --d) {
            pv[static_cast<size_t>(d)] = pv[static_cast<size_t>(d - 1)];
            pick[static_cast<size_t>(d)] = pick[static_cast<size_t>(d - 1)];
          }
          pv[static_cast<size_t>(c)] = v;
          pick[static_cast<size_t>(c)] = j;
          break;
        }
      }
    }
    for (int c = 0; c < kScreened; ++c) {
      const int j = pick[static_cast<size_t>(c)];
      if (j < 0) continue;
      for (int d = -1; d <= 1; ++d)
        if (j + d >= j0 && j + d <= j1) want[static_cast<size_t>(j + d)] = true;
    }
  }
  float sum = 0.0f;
  int cnt = 0;
  for (int parity = 0; parity < 2; ++parity) {
    ax.cells(parity);
    for (int t = 0; t < Axes::axes(parity); ++t) {
      const int j = Axes::index(parity, t);
      if (!want[static_cast<size_t>(j)]) continue;
      prof[static_cast<size_t>(j)] = ax.score(parity, t);
    }
  }
  int best = -1;
  for (int j = j0; j <= j1; ++j) {
    const float v = prof[static_cast<size_t>(j)];
    if (v < 0.0f) continue;
    if (best < 0 || v > prof[static_cast<size_t>(best)]) best = j;
    if ((j - j0) % kGrid == 0) {
      sum += v;
      ++cnt;
    }
  }
  if (best < 0 || cnt == 0 || prof[static_cast<size_t>(best)] <= 0.0f) return e;
  // The peak's neighbours when neither screen asked for them (a grid axis won): scored now,
  // and the peak moves to one that beats it.
  {
    const int np = 1 - (best & 1);  // the neighbours' parity (j even: whole pixel, parity 0)
    bool made = np == 1;            // cells() of parity 1 were made last
    const int b0 = best;
    for (int j : {b0 - 1, b0 + 1}) {
      if (j < j0 || j > j1 || prof[static_cast<size_t>(j)] >= 0.0f) continue;
      if (!made) { ax.cells(np); made = true; }
      const int t = np == 0 ? j / 2 - K : (j - 1) / 2 - (K - 1);
      prof[static_cast<size_t>(j)] = ax.score(np, t);
      if (prof[static_cast<size_t>(j)] > prof[static_cast<size_t>(best)]) best = j;
    }
  }
  const float peak = prof[static_cast<size_t>(best)];
  float off = 0.0f;
  if (best > 0 && best < n - 1 && prof[static_cast<size_t>(best - 1)] >= 0.0f && prof[static_cast<size_t>(best + 1)] >= 0.0f)
    off = parabolic_offset(prof[static_cast<size_t>(best - 1)], peak, prof[static_cast<size_t>(best + 1)]);
  e.col = to_col32<W>(0.5f * (static_cast<float>(best) + off));
  const float mean = sum / static_cast<float>(cnt);
  e.confidence = (peak - mean) / peak;
  e.valid = peak > 0.05f && e.confidence > 0.02f;
  return e;
}

template <int W, int H>
int symmetry_profile(const Frame<W, H>& f, const FrameStats& st, std::array<float, 2 * W>& out) {
  QuantisedFrame<W, H> qf;
  quantise_mi(f, st, qf);
  return symmetry_profile<W, H>(qf, out);
}

template <int W, int H>
ColumnEstimate measure_symmetry(const Frame<W, H>& f, const FrameStats& st) {
  if (!informative(st)) return {};
  QuantisedFrame<W, H> qf;
  quantise_mi(f, st, qf);
  return measure_symmetry<W, H>(qf, st);
}

#define LRNAV_INSTANTIATE(W, H)                                                                        \
  template int symmetry_profile<W, H>(const Frame<W, H>&, const FrameStats&, std::array<float, 2 * W>&); \
  template ColumnEstimate measure_symmetry<W, H>(const Frame<W, H>&, const FrameStats&);              \
  template int symmetry_profile<W, H>(const QuantisedFrame<W, H>&, std::array<float, 2 * W>&);        \
  template ColumnEstimate measure_symmetry<W, H>(const QuantisedFrame<W, H>&, const FrameStats&);
LRNAV_FOR_EACH_FRAME_SIZE(LRNAV_INSTANTIATE)
#undef LRNAV_INSTANTIATE

}  // namespace lrnav
