// SPDX-License-Identifier: MIT
// Integer grey-level histograms with uint16_t counts, and entropy from the n*log2(n) table:
//   H = log2(N) - (1/N) * sum_v n_v log2 n_v   (bits), N = sum_v n_v.
#pragma once

#include <array>
#include <cstdint>

#include "core/nlog2n.h"

namespace lrnav {

// Bins must be a power of two between 2 and 256: a grey level v falls in bin v >> shift.
template <int Bins>
struct Histogram {
  static_assert(Bins >= 2 && Bins <= 256 && (Bins & (Bins - 1)) == 0, "Bins: power of two <= 256");
  static constexpr int kBins = Bins;
  static constexpr int kShift = [] { int s = 0; while ((256 >> s) > Bins) ++s; return s; }();

  std::array<uint16_t, Bins> count{};
  uint16_t total = 0;

  static constexpr int bin_of(uint8_t v) { return v >> kShift; }
  constexpr void clear() { count.fill(0); total = 0; }
  constexpr void add(uint8_t v) { ++count[bin_of(v)]; ++total; }
  constexpr void remove(uint8_t v) { --count[bin_of(v)]; --total; }
};

// Entropy in bits of a table of counts with the given total. 0 for an empty table.
template <size_t N>
constexpr float entropy_bits(const std::array<uint16_t, N>& counts, uint32_t total) {
  if (total == 0) return 0.0f;
  float s = 0.0f;
  for (uint16_t c : counts) s += nlog2n(c);
  const float h = log2_count(total) - s / static_cast<float>(total);
  return h > 0.0f ? h : 0.0f;  // rounding can give -1e-7 for a single-bin histogram
}

template <int Bins>
constexpr float entropy_bits(const Histogram<Bins>& h) {
  return entropy_bits(h.count, h.total);
}

}  // namespace lrnav
