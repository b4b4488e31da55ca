// SPDX-License-Identifier: MIT
// The eight measurements of the filter (chapter 5, eq. 5.7): five heading measures
// (chapter 3) and three distance-to-end measures (chapter 4). The order is the order of
// the columns of `lrnav replay` (issue 2), not that of Table 5.1; kalman_filter.h maps
// Table 5.1's rows onto it.
#pragma once

#include <cstddef>
#include <cstdint>

namespace lrnav {

enum class MeasureId : uint8_t {
  col_entropy = 0,   // 3.1 maximum column entropy
  col_symmetry,      // 3.2 maximum left/right mutual-information symmetry
  col_phase,         // 3.3 minimum Sobel aggregate phase
  col_vp,            // 3.4 vanishing point by self-similarity
  col_lights,        // 3.5 median of bright pixels (ceiling lights)
  dist_ttc,          // 4.1 time-to-collision
  dist_jeffrey,      // 4.2 Jeffrey divergence
  dist_entropy,      // 4.3 entropy difference
};

inline constexpr int kHeadingMeasures = 5;
inline constexpr int kDistanceMeasures = 3;
inline constexpr int kMeasures = kHeadingMeasures + kDistanceMeasures;

constexpr size_t index_of(MeasureId m) { return static_cast<size_t>(m); }
constexpr bool is_heading_measure(MeasureId m) { return index_of(m) < kHeadingMeasures; }

constexpr const char* measure_name(MeasureId m) {
  switch (m) {
    case MeasureId::col_entropy: return "col_entropy";
    case MeasureId::col_symmetry: return "col_symmetry";
    case MeasureId::col_phase: return "col_phase";
    case MeasureId::col_vp: return "col_vp";
    case MeasureId::col_lights: return "col_lights";
    case MeasureId::dist_ttc: return "dist_ttc";
    case MeasureId::dist_jeffrey: return "dist_jeffrey";
    case MeasureId::dist_entropy: return "dist_entropy";
  }
  return "unknown";
}

}  // namespace lrnav
