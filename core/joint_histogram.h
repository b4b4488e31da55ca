// SPDX-License-Identifier: MIT
// The 8 x 8 joint histogram of two quantised images (8 contrast-normalised bins each) that the
// mutual-information measures use: maximum symmetry (section 3.2, eq. 3.1) and the vanishing
// point by self-similarity (section 3.4). A sample's cell is a * 8 + b, built by one OR from a
// level pre-multiplied by 8 and a plain one. The counts are bytes when there are at most 255 samples
// (32x24: 96 pairs for the symmetry, 192 for the self-similarity), so a row of eight cells is one
// 64-bit word whose byte sum is a multiply, and the marginal over the rows is a sum of words
// (no byte carries: every column total is <= the sample count).
//
// The n log2 n sums are taken in the same order as core/nlog2n.h's sum_nlog2n_64 and the
// measures' earlier uint16 tables (the results are the same to the last bit).
#pragma once

#include <cstdint>
#include <type_traits>

#include "core/nlog2n.h"

namespace lrnav {

inline constexpr int kJointCells = 64;

// Byte cells when a frame size gives at most 255 samples (32x24 and smaller), uint16 cells
// otherwise (64x48: 384 symmetry pairs, 768 self-similarity samples).
template <int Samples>
using joint_count_t = std::conditional_t<(Samples <= 255), uint8_t, uint16_t>;

template <typename T>
struct alignas(16) Joint8x8 {
  static_assert(std::is_same_v<T, uint8_t> || std::is_same_v<T, uint16_t>);
  T c[kJointCells];
};

// Sum of n log2 n over the 64 cells, in four independent chains (cell i in chain i % 4).
template <typename T>
inline float joint_sum_nlog2n(const Joint8x8<T>& j) {
  float s0 = 0.0f, s1 = 0.0f, s2 = 0.0f, s3 = 0.0f;
#pragma GCC unroll 16
  for (int i = 0; i < kJointCells; i += 4) {
    s0 += kNLog2N[j.c[i]];
    s1 += kNLog2N[j.c[i + 1]];
    s2 += kNLog2N[j.c[i + 2]];
    s3 += kNLog2N[j.c[i + 3]];
  }
  return (s0 + s1) + (s2 + s3);
}

// Row d of a byte joint (its eight cells) as one little-endian word.
inline uint64_t joint_row(const Joint8x8<uint8_t>& j, int d) {
  uint64_t r;
  __builtin_memcpy(&r, j.c + 8 * d, sizeof r);
  return r;
}

// Sum of the eight bytes of a word whose byte total is < 256: the top byte of x * 0x0101...01.
constexpr uint32_t byte_sum(uint64_t x) { return static_cast<uint32_t>((x * 0x0101010101010101ull) >> 56); }

// Sum of n log2 n over the row marginal (the first image's histogram: each row's total),
// rows in order 0..7 in one chain.
template <typename T>
inline float joint_rows_nlog2n(const Joint8x8<T>& j) {
  float s = 0.0f;
  if constexpr (sizeof(T) == 1) {
#pragma GCC unroll 8
    for (int d = 0; d < 8; ++d) s += kNLog2N[byte_sum(joint_row(j, d))];
  } else {
    for (int d = 0; d < 8; ++d) {
      uint32_t t = 0;
      for (int w = 0; w < 8; ++w) t += j.c[8 * d + w];
      s += kNLog2N[t];
    }
  }
  return s;
}

// Sum of n log2 n over the column marginal (the second image's histogram: the sum of the
// rows), columns in order 0..7 in one chain.
template <typename T>
inline float joint_cols_nlog2n(const Joint8x8<T>& j) {
  float s = 0.0f;
  if constexpr (sizeof(T) == 1) {
    uint64_t t = joint_row(j, 0);
#pragma GCC unroll 8
    for (int d = 1; d < 8; ++d) t += joint_row(j, d);
#pragma GCC unroll 8
    for (int w = 0; w < 8; ++w) s += kNLog2N[(t >> (8 * w)) & 0xffu];
  } else {
    for (int w = 0; w < 8; ++w) {
      uint32_t t = 0;
      for (int d = 0; d < 8; ++d) t += j.c[8 * d + w];
      s += kNLog2N[t];
    }
  }
  return s;
}

}  // namespace lrnav
